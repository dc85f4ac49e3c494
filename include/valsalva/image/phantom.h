#pragma once
/**
 * A synthetic CT of an aortic root with a known lumen, for tests with an exact answer: a
 * straight left-ventricular outflow tract, the annulus, a root with three sinus lobes, the
 * sinotubular junction, and an ascending aorta that curves away. The lumen is bright (contrast,
 * 350 HU) in soft tissue (40 HU), with partial volume at its edge (2^3 samples per voxel) and
 * Gaussian noise, as in a CTA. Lengths in cm; the root's axis is z.
 */
#include <valsalva/image/ct_volume.h>

namespace valsalva::image
{
  struct AorticRootPhantom
  {
    double annulus_diameter = 2.7;  ///< at z = annulus_z
    double sinus_diameter   = 3.5;  ///< largest lobe-to-centre distance times 2, at z = sinus_z
    double stj_diameter     = 3.4;  ///< sinotubular junction, at z = stj_z
    double lvot_diameter    = 2.4;  ///< below the annulus
    double aorta_diameter   = 3.2;  ///< ascending aorta
    double annulus_z = 1.5, sinus_z = 2.5, stj_z = 3.5, length = 8;
    double curvature_start = 4.5;   ///< above this the centreline bends in x: 0.1 (z - start)^2
    double lumen_hu = 350, tissue_hu = 40, noise_hu = 25;
    double spacing  = 0.1;          ///< voxel size, cm
    unsigned int seed = 1;

    /// Whether @p x lies in the lumen (the exact answer).
    bool in_lumen(const dealii::Point<3> &x) const;
    /// The lumen's radius at height @p z in direction @p theta around the centreline.
    double radius(const double z, const double theta) const;
    dealii::Point<3> centre(const double z) const;
    /// The distance of @p x from the lumen's surface, measured radially from the centreline in
    /// the plane z = x[2] (exact where the centreline is straight: below curvature_start).
    double radial_surface_distance(const dealii::Point<3> &x) const;
    /// The exact lumen area of the slice at height @p z (numerical quadrature over theta).
    double area(const double z) const;
    CTVolume make_volume() const;
  };
} // namespace valsalva::image
