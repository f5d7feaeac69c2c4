// A network's trainable state inside a checkpoint payload (core/common/checksummed_file.h's
// PayloadWriter / PayloadReader): flat weights (layout text, hash, values), optimiser state
// (kind, layout text, hash, step, values) and normaliser state (mean, var, count), each written
// and read in that field order. The on-policy learner's and the discriminator's checkpoints are
// sequences of these, so both read and write the same bytes for the same state.
#pragma once

#include "core/common/checksummed_file.h"
#include "core/nets/normaliser.h"
#include "core/nets/optimiser.h"
#include "core/nets/serialisation.h"

namespace apprentice::nets {

void PutWeights(PayloadWriter& w, const Parameters& p);
// Throws Error(kCorrupt) (from the reader) when the payload ends early.
FlatWeights GetWeights(PayloadReader& r);

void PutOptimiserState(PayloadWriter& w, const OptimiserState& s);
OptimiserState GetOptimiserState(PayloadReader& r);

void PutNormaliserState(PayloadWriter& w, const NormaliserState& s);
NormaliserState GetNormaliserState(PayloadReader& r);

}  // namespace apprentice::nets
