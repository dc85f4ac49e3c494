#include <valsalva/base/exceptions.h>
#include <valsalva/image/slice_pictures.h>

#include "itk_image.h"

#include <itkPNGImageIOFactory.h>
#include <itkRGBPixel.h>

#include <cmath>
#include <mutex>

namespace valsalva::image
{
  using namespace dealii;

  PictureLayer mesh_layer(const Triangulation<3> &tria, const std::array<unsigned char, 3> &colour, const unsigned int n)
  {
    PictureLayer layer;
    layer.colour = colour;
    for (const auto &cell : tria.active_cell_iterators())
      {
        AssertThrow(cell->reference_cell().is_hyper_cube(), ExcMessage("mesh_layer(): hexahedra only"));
        for (unsigned int a = 0; a < n; ++a)
          for (unsigned int b = 0; b < n; ++b)
            for (unsigned int c = 0; c < n; ++c)
              {
                const double t[3] = {(a + 0.5) / n, (b + 0.5) / n, (c + 0.5) / n};
                Point<3>     x;
                for (unsigned int v = 0; v < 8; ++v)
                  {
                    double w = 1;
                    for (unsigned int d = 0; d < 3; ++d)
                      w *= (v >> d) & 1 ? t[d] : 1 - t[d];
                    x += w * cell->vertex(v);
                  }
                layer.points.push_back(x);
              }
      }
    return layer;
  }

  std::vector<std::string> write_slice_pictures(const CTVolume &image, const LabelVolume &lumen, const Point<3> &through,
                                                const std::vector<PictureLayer> &layers, const std::string &prefix,
                                                const PictureSettings &settings)
  {
    static std::once_flag once;
    std::call_once(once, [] { itk::PNGImageIOFactory::RegisterOneFactory(); });
    using Rgb     = itk::RGBPixel<unsigned char>;
    using Picture = itk::Image<Rgb, 2>;

    const Point<3>     centre = image.continuous_index(through);
    const char        *names[3] = {"sagittal", "coronal", "axial"};
    std::vector<std::string> files;
    for (const unsigned int fixed : {2u, 1u, 0u})
      {
        // Columns along the first free axis, rows along the second (the slice axis k upward).
        const unsigned int u = fixed == 0 ? 1 : 0, w = fixed == 2 ? 1 : 2;
        const long         slice = std::clamp<long>(std::lround(centre[fixed]), 0, image.size[fixed] - 1);
        const unsigned int nu = image.size[u], nw = image.size[w], zoom = settings.zoom;
        std::vector<std::array<unsigned char, 3>> pixels(nu * nw);
        auto index = [&](const unsigned int a, const unsigned int b) {
          unsigned int ijk[3];
          ijk[fixed] = slice;
          ijk[u]     = a;
          ijk[w]     = b;
          return image.linear_index(ijk[0], ijk[1], ijk[2]);
        };
        for (unsigned int b = 0; b < nw; ++b)
          for (unsigned int a = 0; a < nu; ++a)
            {
              const double        grey = std::clamp((image.values[index(a, b)] - settings.window_low) /
                                                      (settings.window_high - settings.window_low), 0.0, 1.0);
              const unsigned char g    = static_cast<unsigned char>(255 * grey);
              pixels[b * nu + a]       = {{g, g, g}};
              // The lumen's outline: lumen voxels with an in-slice neighbour outside it.
              if (lumen.labels[index(a, b)] != 0 &&
                  ((a > 0 && !lumen.labels[index(a - 1, b)]) || (a + 1 < nu && !lumen.labels[index(a + 1, b)]) ||
                   (b > 0 && !lumen.labels[index(a, b - 1)]) || (b + 1 < nw && !lumen.labels[index(a, b + 1)])))
                pixels[b * nu + a] = {{40, 220, 60}};
            }
        for (const auto &layer : layers)
          for (const auto &x : layer.points)
            {
              const Point<3> c = image.continuous_index(x);
              if (std::abs(c[fixed] - slice) > 0.5)
                continue;
              const long a = std::lround(c[u]), b = std::lround(c[w]);
              if (a >= 0 && a < long(nu) && b >= 0 && b < long(nw))
                pixels[b * nu + a] = layer.colour;
            }

        auto              picture = Picture::New();
        Picture::RegionType region;
        region.SetSize(0, nu * zoom);
        region.SetSize(1, nw * zoom);
        picture->SetRegions(region);
        picture->Allocate();
        for (unsigned int y = 0; y < nw * zoom; ++y)
          for (unsigned int x = 0; x < nu * zoom; ++x)
            {
              // Row 0 of a PNG is its top: the highest b (head) for the coronal and sagittal views.
              const unsigned int b = fixed == 2 ? y / zoom : nw - 1 - y / zoom;
              const auto        &p = pixels[b * nu + x / zoom];
              Rgb                rgb;
              rgb.Set(p[0], p[1], p[2]);
              picture->SetPixel({{long(x), long(y)}}, rgb);
            }
        const std::string file = prefix + "-" + names[fixed] + ".png";
        itk_image::write<Picture>(picture, file, "picture");
        files.push_back(file);
      }
    return files;
  }
} // namespace valsalva::image
