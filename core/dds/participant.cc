#include "core/dds/participant.h"

#include <cstdlib>
#include <optional>
#include <utility>

#include "core/dds/dds_error.h"
#include "core/dds/loopback_profile.h"
#include "core/dds/security.h"

namespace apprentice::dds {

const std::string& LoopbackProfileXml() {
  static const std::string xml(kLoopbackProfileXml);
  return xml;
}

bool EnsureDdsProfile() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && uri[0] != '\0') return false;
  // Cyclone accepts inline XML in CYCLONEDDS_URI. Exported so child processes inherit it.
  setenv("CYCLONEDDS_URI", LoopbackProfileXml().c_str(), 1);
  return true;
}

Participant::Participant(uint32_t domain_id, const std::string& domain_config)
    : domain_id_(domain_id) {
  EnsureDdsProfile();
  if (!domain_config.empty()) {
    // Cyclone reads a comma-separated list of profiles and XML fragments, later ones winning.
    // The domain entity is never deleted here: that would delete every participant in it.
    const std::string config = std::string(std::getenv("CYCLONEDDS_URI")) + "," + domain_config;
    const dds_entity_t domain = dds_create_domain(domain_id, config.c_str());
    if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) {  // not_met: exists already
      CheckDds(domain, "creating DDS domain " + std::to_string(domain_id));
    }
  }
  dds_qos_t* qos = nullptr;
  const std::optional<SecurityIdentity> security = CurrentSecurity();
  if (security) {
    qos = dds_create_qos();
    AddSecurityProperties(qos, *security);
  }
  const dds_entity_t handle = dds_create_participant(domain_id, qos, nullptr);
  if (qos != nullptr) dds_delete_qos(qos);
  handle_ =
      CheckDds(handle, "creating DDS participant on domain " + std::to_string(domain_id) +
                           (security ? " with DDS Security identity '" + security->role + "' of " +
                                           security->dir + " (Cyclone's log says why)"
                                     : std::string()));
}

Participant::~Participant() {
  if (handle_ > 0) dds_delete(handle_);
}

Participant::Participant(Participant&& other) noexcept
    : handle_(std::exchange(other.handle_, 0)), domain_id_(other.domain_id_) {}

Participant& Participant::operator=(Participant&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = std::exchange(other.handle_, 0);
    domain_id_ = other.domain_id_;
  }
  return *this;
}

}  // namespace apprentice::dds
