// A DDS domain participant, and the loopback fallback profile.
#pragma once

#include <cstdint>
#include <string>

#include <dds/dds.h>

namespace apprentice::dds {

// The loopback-only profile (deploy/cyclonedds-loopback.xml) compiled into the binary.
const std::string& LoopbackProfileXml();

// When CYCLONEDDS_URI is unset, sets it to the embedded loopback profile so that this process
// and its children never fall back to Cyclone's multicast default. Returns true if it did.
// Called by Participant before the first domain is created.
bool EnsureDdsProfile();

// Owns a dds participant; deleting it deletes every entity created under it (Cyclone
// semantics), so it must outlive the readers and writers made from it. Move-only.
class Participant {
 public:
  // domain_config: Cyclone XML appended to this process's profile (CYCLONEDDS_URI) for this
  // domain, when this process creates the domain first; "" = the profile as it is.
  explicit Participant(uint32_t domain_id, const std::string& domain_config = "");
  ~Participant();
  Participant(Participant&& other) noexcept;
  Participant& operator=(Participant&& other) noexcept;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return handle_; }
  uint32_t domain_id() const { return domain_id_; }

 private:
  dds_entity_t handle_ = 0;
  uint32_t domain_id_ = 0;
};

}  // namespace apprentice::dds
