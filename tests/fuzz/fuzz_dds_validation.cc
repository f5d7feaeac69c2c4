// The sample validation of every DDS topic type (core/dds/validation.h): a sample of the type
// the first byte names is built from the input (tests/fuzz/sample_codec.h: fuzzed scalars,
// sequence lengths and contents, strings) and goes through a Validator<T> (header, content and
// sequence checks) and CheckContent with the limits of a configured run. A rejection is fine;
// a crash, a sanitizer report or an exception is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/dds/validation.h"
#include "tests/fuzz/sample_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apprentice;
  if (size == 0) return 0;
  const std::string_view in(reinterpret_cast<const char*>(data) + 1, size - 1);
  fuzz::WithTopic(data[0], [&](auto sample) {
    fuzz::SampleDecoder d(in);
    d.Raw(&sample, sizeof sample);
    fuzz::Fields(d, sample);
    dds::RejectCounters counters;
    // The run id of the seed corpus; with the hopper-sized dims of tests/dds/sample_builders.h.
    dds::Validator<decltype(sample)> any("fuzz-run", dds::ValidationLimits{}, &counters);
    (void)any.Accept(sample);
    (void)any.Accept(sample);  // a duplicate: the sequence check
    dds::ValidationLimits hopper;
    hopper.obs_dim = 11;
    hopper.act_dim = 3;
    hopper.max_chunk_steps = 64;
    hopper.max_batch_size = 256;
    hopper.max_parameters = 1u << 16;
    (void)dds::CheckContent(sample, hopper);
  });
  return 0;
}
