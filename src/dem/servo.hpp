#pragma once
// Stress-controlled walls (servo walls; issue 15, docs/theory/dem.md "Walls"): before each
// step the servo measures the normal stress on its walls from the last
// step's contact forces and sets their velocities so that the stress moves
// towards its target:
//
//   v = G (sigma_target - sigma),   G = alpha A / (k_n N_c dt),
//
// v positive into the specimen, A the wall's area in contact with the
// specimen, k_n N_c the summed stiffness of its N_c contacts (each k_n +
// c_n / dt: the dashpot's per-step stiffness included), alpha < 1 the
// relaxation factor: alpha = 1 would remove the whole stress error in one
// step if the contacts were the only springs, so alpha = 0.5 keeps the loop
// stable with margin. This is the servo of PFC (Itasca, PFC3D manual, "servo-control of walls") and of YADE's
// TriaxialStressController (its wall velocity from the stress error over the
// stiffness of the wall's contacts). The speed is capped at max_speed and at
// max_strain_rate times the wall's distance from the centre (a wall without
// contacts approaches at the cap), so that the specimen stays quasi-static:
// at a strain rate e the loading's inertial number is about e d sqrt(rho /
// sigma).
//
// Walls by name (ContainerSpec::walls): the top platen "zmax" (a plane)
// carries the axial stress; the lateral stress acts on the cylinder "mantle"
// (its radius moves) or on the box's "xmin", "xmax", "ymin", "ymax" (each
// pair moves symmetrically, x and y controlled separately). The base
// ("zmin" or the outlet "plate") stays fixed. A target of 0 leaves that wall
// fixed: the top alone under control with fixed sides is an oedometric (K0)
// loading, top and sides under the same stress an isotropic one.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/engine.hpp"

namespace dfmdem {

struct ServoSettings {
  double axial_stress = 0;    // target on the top platen [Pa]; 0: the platen is fixed
  double lateral_stress = 0;  // target on the side walls [Pa]; 0: the sides are fixed
  double alpha = 0.5;         // relaxation factor of the gain, in (0, 1)
  double max_speed = 0.05;    // cap on any wall's speed [m/s]
  double max_strain_rate = 0; // cap on speed / (the wall's distance from the centre) [1/s]; 0: none
  bool lead_guard = false;    // loading: neither the platen nor the sides aim far above the other's stress
  // Walls following a steadily moving specimen (a triaxial test's dilation
  // or contraction; suffusion runs use feed_forward below): a
  // controlled wall's speed is the gain's plus a running mean of its own
  // speed over this time [s] (0: the proportional law alone).
  // The proportional law lags a wall that must keep moving by v / G: S5's
  // mantle read sigma_3 14 % high at 25 kPa over the test. The running mean
  // takes over the steady part, so the stress error decays to zero (an
  // integral action of time constant `follow`, stable while it is long
  // against the servo's own response, dt / alpha).
  double follow = 0;
  // A controlled wall also moves with the grains it touches (their speed
  // towards it, weighted by the contacts' stiffness: DemEngine::
  // wall_contact_speeds), so that the proportional law corrects only the
  // stress error, not the specimen's own motion. Without it a wall lags a
  // specimen that shortens at speed u by a stress error u / G: S4 at 25
  // kPa, whose loose skeleton slips under seepage, read its platen 7.4 %
  // low over half a millisecond. Not with `follow` (that mean would count
  // the grains' motion twice).
  bool feed_forward = false;
};

// The wall stresses and the enclosed geometry, as measured on the last step.
struct ServoReading {
  double axial = 0;     // top platen normal stress [Pa]
  double lateral = 0;   // mean normal stress on the side walls [Pa]
  double lateral_x = 0, lateral_y = 0;  // box: per axis [Pa]
  double height = 0;    // platen to base [m]
  double platen_area = 0;  // the platen's area in contact with the specimen [m^2]
  double volume = 0;    // between base, platen and sides [m^3]
};

class WallServo {
 public:
  // Finds the walls by name in e.walls; throws std::invalid_argument naming
  // the missing wall when a target has no wall to act on.
  WallServo(const DemEngine& e, ServoSettings s);

  // Measures (from the walls' normal forces of the last step) and sets the
  // velocities of the controlled walls for the next step.
  ServoReading update(DemEngine& e);
  // Measures without changing anything.
  ServoReading measure(const DemEngine& e) const;
  // Stops every controlled wall (e.g. to hold the geometry).
  void stop(DemEngine& e) const;

  const ServoSettings& settings() const { return s_; }

  // The running mean speeds of ServoSettings::follow [m/s]: a run's
  // checkpoint carries them, so that a restart steps on as the run would.
  struct FollowState {
    double top = 0, mantle = 0, x = 0, y = 0;
  };
  FollowState& follow_state() { return follow_; }

 private:
  double gain(const DemEngine& e, std::size_t wall, double area) const;
  double base_z(const DemEngine& e) const;

  ServoSettings s_;
  FollowState follow_;
  std::size_t base_ = 0;
  std::optional<std::size_t> top_, mantle_, xmin_, xmax_, ymin_, ymax_;
  std::vector<std::uint8_t> controlled_;  // by wall index: the walls this servo moves
};

}  // namespace dfmdem
