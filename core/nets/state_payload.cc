#include "core/nets/state_payload.h"

namespace apprentice::nets {

void PutWeights(PayloadWriter& w, const Parameters& p) {
  const FlatWeights f = ExportWeights(p);
  w.PutBytes(f.layout);
  w.Put<uint64_t>(f.layout_hash);
  w.PutVector(f.values);
}

FlatWeights GetWeights(PayloadReader& r) {
  FlatWeights f;
  f.layout = r.GetBytes();
  f.layout_hash = r.Get<uint64_t>();
  r.GetVector(f.values);
  return f;
}

void PutOptimiserState(PayloadWriter& w, const OptimiserState& s) {
  w.PutBytes(s.kind);
  w.PutBytes(s.layout);
  w.Put<uint64_t>(s.layout_hash);
  w.Put<int64_t>(s.step);
  w.PutVector(s.values);
}

OptimiserState GetOptimiserState(PayloadReader& r) {
  OptimiserState s;
  s.kind = r.GetBytes();
  s.layout = r.GetBytes();
  s.layout_hash = r.Get<uint64_t>();
  s.step = r.Get<int64_t>();
  r.GetVector(s.values);
  return s;
}

void PutNormaliserState(PayloadWriter& w, const NormaliserState& s) {
  w.PutVector(s.mean);
  w.PutVector(s.var);
  w.Put<double>(s.count);
}

NormaliserState GetNormaliserState(PayloadReader& r) {
  NormaliserState s;
  r.GetVector(s.mean);
  r.GetVector(s.var);
  s.count = r.Get<double>();
  return s;
}

}  // namespace apprentice::nets
