#include "sim/checkpoint_coupled.hpp"

#include "io/archive.hpp"

namespace dfmdem {

namespace {

template <class Ar, class S>
  requires state_of<S, CoupledModel::State>
void fields(Ar& ar, S& s) {
  ar.pod(s.dem_steps);
  ar.pod(s.updated_at);
  ar.pod(s.stats);
  ar.pod(s.bc);
  ar.vec(s.u_by_id);
  ar.vec(s.fp_by_id);
  ar.vec(s.phi_by_id);
  ar.vec(s.a_by_id);
  ar.vec(s.b_by_id);
}

}  // namespace

void save_coupled(BinaryWriter& out, const CoupledModel& model) {
  const CoupledModel::State s = model.state();
  SaveArchive ar(out);
  ar.begin("coupled");
  fields(ar, s);
  ar.end();
}

void load_coupled(BinaryReader& in, CoupledModel& model) {
  CoupledModel::State s;
  LoadArchive ar(in);
  ar.begin("coupled");
  fields(ar, s);
  ar.end();
  model.restore(s);
}

}  // namespace dfmdem
