// DDS Security (authentication, access control, encryption) for this process's participants.
//
// Off unless a certificate directory is named (scripts/make_certs.sh RUN_DIR makes
// RUN_DIR/certs): by --secure DIR (core/runtime: every process), else by $APPRENTICE_DDS_SECURITY.
// The identity is the role whose certificate and key this process presents: --identity ROLE,
// else $APPRENTICE_DDS_IDENTITY, else the process's own role (SetDefaultIdentity: the learner is
// "learner", apprentice-ctl and the monitor "operator", ...). Why participant QoS properties
// rather than a <DDSSecurity> section of the XML profile: the profile (loopback, LAN, peers)
// stays one file for every role and host, and only the identity differs per process.
#pragma once

#include <dds/dds.h>

#include <optional>
#include <string>

namespace apprentice::dds {

struct SecurityIdentity {
  std::string dir;   // the run's certs directory (ca.pem, governance.p7s, permissions.p7s, ROLE.*)
  std::string role;  // ROLE.pem and ROLE.key in dir
};

// The roles scripts/make_certs.sh makes identities for.
inline constexpr const char* kSecurityRoles[] = {"replay", "learner",   "discriminator",
                                                 "actor",  "evaluator", "operator"};

// Explicit choices (the command line); "" leaves that part to the environment. Call before the
// first participant.
void SetSecurity(const std::string& dir, const std::string& role);
// The identity used when security is on and no role was chosen explicitly.
void SetDefaultIdentity(const std::string& role);

// nullopt: security off. Throws Error(kConfig) when it is on but no identity is known, the role
// is not a plain name, or one of its files is missing.
std::optional<SecurityIdentity> CurrentSecurity();

// Where Cyclone's security plugins are: $APPRENTICE_DDS_SECURITY_PLUGINS, else the directory
// found at build time (Debian: /usr/lib/<arch>/libddsc0debian).
std::string SecurityPluginDir();

// Adds the dds.sec.* properties of identity to a participant QoS.
void AddSecurityProperties(dds_qos_t* qos, const SecurityIdentity& identity);

}  // namespace apprentice::dds
