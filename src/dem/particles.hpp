#pragma once
// ParticleStore: every sphere of a simulation as a struct of arrays.
//
// Index i is the particle's current slot; it changes when particles are
// removed (swap-and-pop) or re-sorted for memory locality. id[i] is stable for
// the particle's whole life; index_of(id) maps back. Code that keeps particle
// references across steps (contact history, the fluid coupling, monitors)
// keys them by id, or re-reads permutation_count() to notice a re-sort.
#include <cstdint>
#include <vector>

#include "core/kind.hpp"
#include "core/vec3.hpp"

namespace dfmdem {

// Per-particle flags (bit set).
enum ParticleFlag : std::uint8_t {
  kFixed = 1,     // translation frozen (velocity kept at its value, usually 0)
  kNoRotate = 2,  // rotation frozen
};

struct ParticleStore {
  std::vector<Vec3> x;             // centre position [m]
  std::vector<Vec3> v;             // velocity [m/s]
  std::vector<Vec3> w;             // angular velocity [rad/s]
  std::vector<Vec3> f;             // contact + wall force of the last step [N]
  std::vector<Vec3> t;             // contact + wall torque of the last step [N m]
  std::vector<Vec3> f_ext;         // persistent external force, e.g. fluid drag [N]
  std::vector<double> r;           // radius [m]
  std::vector<double> m;           // mass [kg]
  std::vector<double> inv_m;       // 1/m [1/kg], 0 for fixed particles
  std::vector<double> inv_I;       // 1/(2/5 m r^2) [1/(kg m^2)], 0 when rotation is frozen
  std::vector<double> eta;         // global viscous damping coefficient [kg/s]
  std::vector<std::uint16_t> mat;  // material index
  std::vector<Kind> kind;
  std::vector<std::uint8_t> flags;
  std::vector<std::int64_t> id;  // stable id
  // f_ext is read by the integrator only while this is true (whoever fills
  // f_ext sets it); keeps the array out of the hot loop of pure DEM runs.
  bool external_forces_active = false;

  std::size_t size() const { return x.size(); }

  // Adds a sphere at rest; returns its index. Mass follows from radius and the
  // given density [kg/m^3]. The id is the next unused one.
  std::size_t add(const Vec3& pos, double radius, double density, std::uint16_t material,
                  Kind k = Kind::Coarse);
  // Changes radius (and mass, inertia) of particle i, keeping its density.
  void set_radius(std::size_t i, double radius);
  void set_flags(std::size_t i, std::uint8_t fl);
  // Removes particle i by moving the last one into its slot.
  void remove(std::size_t i);
  // Reorders all arrays: new slot k holds the particle that was at order[k].
  void permute(const std::vector<std::uint32_t>& order);

  // Index of a live id, or -1 if it was removed or never existed.
  std::int64_t index_of(std::int64_t pid) const {
    return (pid >= 0 && pid < static_cast<std::int64_t>(slot_of_id_.size())) ? slot_of_id_[pid]
                                                                             : -1;
  }
  std::int64_t next_id() const { return static_cast<std::int64_t>(slot_of_id_.size()); }
  std::uint64_t permutation_count() const { return permutations_; }
  // Checkpoint restart: after the public arrays were assigned (all of one
  // size, ids unique), rebuilds the id -> slot map with ids below next_id
  // that are not in `id` retired, and sets the permutation counter.
  // Throws std::invalid_argument on inconsistent arrays.
  void restore_index(std::int64_t next_id, std::uint64_t permutations);
  double density(std::size_t i) const;

 private:
  void refresh_inverse(std::size_t i);
  std::vector<std::int64_t> slot_of_id_;
  std::uint64_t permutations_ = 0;
};

}  // namespace dfmdem
