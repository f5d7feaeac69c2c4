// Accepts a stream (weights, sample replies) only from one sender: the sender id the run config
// names, and of the writers claiming that id, only the DDS writer it first heard from. Why: the
// header's sender id is written by the sender itself, so without DDS Security anyone on the
// partition can claim the learner's id; the DDS writer (the sample info's publication handle)
// cannot be claimed by another participant. A second writer with the same id is taken as the
// sender restarted only when its incarnation (start time) is newer than the pinned one and the
// pinned writer is gone (no longer matched: a restarted process's old writer is); until then its
// samples are rejected and counted. Incarnations beyond now + the clock skew are rejected before
// this (CheckIncarnation).
//
// What remains possible without Security: a forger that claims the sender's id before the real
// sender is first heard from, or after the real sender died, is pinned instead of it (until it
// goes). Not thread-safe.
#pragma once

#include <dds/dds.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "core/dds/sequence.h"
#include "core/dds/topics.h"
#include "core/dds/validation.h"

namespace apprentice::dds {

class WriterPin {
 public:
  // expected_sender "": any sender id (the first writer heard from is pinned all the same).
  explicit WriterPin(std::string expected_sender = "") : expected_(std::move(expected_sender)) {}

  // Whether a sample of that header from that writer may be taken; pinned_alive(): whether the
  // pinned writer is still matched (e.g. Reader::WriterMatched; asked only of another writer).
  // Changes nothing: Adopt() does, once the sample also passed validation, so a malformed sample
  // never moves the pin.
  template <typename Alive>
  std::optional<Rejection> Check(const Header& header, dds_instance_handle_t writer,
                                 Alive&& pinned_alive) const {
    const std::string_view sender = GetString(header.sender_id);
    if (!expected_.empty() && sender != expected_)
      return Rejection{RejectReason::kUnknownSender,
                       "from '" + std::string(sender) + "', expected '" + expected_ + "'"};
    if (auto r = CheckIncarnation(header)) return r;
    if (writer_ == 0 || writer == writer_) return std::nullopt;
    const bool alive = pinned_alive();
    if (header.incarnation > incarnation_ && !alive) return std::nullopt;  // a restart
    return Rejection{RejectReason::kUnknownSender,
                     "another writer claims to be '" + std::string(sender) + "'" +
                         (alive ? " while the first one is alive" : " with an older start")};
  }

  void Adopt(const Header& header, dds_instance_handle_t writer) {
    if (writer_ != 0 && writer != writer_) ++repins_;
    if (writer != writer_) incarnation_ = 0;
    writer_ = writer;
    incarnation_ = std::max(incarnation_, header.incarnation);
  }

  dds_instance_handle_t writer() const { return writer_; }
  uint64_t repins() const { return repins_; }
  const std::string& expected() const { return expected_; }

 private:
  std::string expected_;
  dds_instance_handle_t writer_ = 0;
  uint64_t incarnation_ = 0;
  uint64_t repins_ = 0;
};

}  // namespace apprentice::dds
