#pragma once
/**
 * Weights the partition of the fluid mesh by the immersed coupling's work. Without it p4est
 * gives every rank the same number of fluid cells, and the few cells that the parts reach (where
 * the kernel weights, interpolation and spreading are computed, most of a 3D step) may fall to
 * one rank: the coupling of the 3D demo then took as long on two ranks as on one.
 *
 * A cell weighs cell_weight plus the number of Lagrangian points whose kernel may reach it.
 * The weights are taken from the couplings' last search whenever the triangulation refines or
 * repartitions (its pre_distributed_* signals), and forgotten afterwards, so that loading a
 * checkpoint partitions by cell count alone, in a continued run and a restarted one alike (the
 * run then repartitions by work once the points are placed).
 */
#include <valsalva/scene/immersed_structures.h>

#include <deal.II/distributed/tria.h>

#include <boost/signals2/connection.hpp>

#include <map>
#include <string>
#include <vector>

namespace valsalva
{
  template <int dim>
  class CouplingLoadBalance
  {
  public:
    /// One cell's fluid work in units of one point-cell pair of the coupling. Measured on the
    /// 3D demo (Q2/Q1, IB_3 and IB_6, one rank, bench/coupling_partition.py): the fluid solve
    /// took 2.0 ms per cell and step, the coupling 1.5 us per point-cell pair and step. Since
    /// the coupling keeps its kernel factors (20 December) a pair costs 0.69 us and a cell
    /// 1.1 ms, a ratio of about 1700; 20 steps of the demo on 2 ranks took 34-40 s for weights
    /// of 1300 to 5000 and by cell count alike, so the weight is left as it was.
    static constexpr unsigned int cell_weight = 1300;

    /// @p weighted false: only measures (balance()); the partition stays by cell count.
    CouplingLoadBalance(dealii::parallel::distributed::Triangulation<dim> &triangulation,
                        const ImmersedStructures<dim>                     &structures,
                        const bool                                         weighted);
    bool weighted() const { return !connections_.empty(); }
    ~CouplingLoadBalance();

    /// How the current partition shares the coupling, from the couplings' last search.
    struct Balance
    {
      double total_pairs    = 0; ///< all ranks' point-cell pairs
      double pair_imbalance = 1; ///< the largest rank's share of the pairs over the mean (1: balanced)
      double work_imbalance = 1; ///< the same for what the weights balance: cell_weight per cell plus the pairs
    };
    /// (collective)
    Balance balance() const;

  private:
    unsigned int weight(const typename dealii::Triangulation<dim>::cell_iterator &cell,
                        const typename dealii::Triangulation<dim>::CellStatus     status) const;
    unsigned int load(const dealii::CellId &id) const;

    dealii::parallel::distributed::Triangulation<dim> &triangulation_;
    const ImmersedStructures<dim>                     &structures_;
    std::map<dealii::CellId, unsigned int>             loads_;
    std::vector<boost::signals2::connection>           connections_;
  };
} // namespace valsalva
