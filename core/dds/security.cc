#include "core/dds/security.h"

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "core/common/error.h"

#ifndef APPRENTICE_DDS_SECURITY_PLUGIN_DIR
#define APPRENTICE_DDS_SECURITY_PLUGIN_DIR "/usr/lib/x86_64-linux-gnu/libddsc0debian"
#endif

namespace apprentice::dds {
namespace {

struct Choice {
  std::mutex mutex;
  std::string dir, role, default_role;
};
Choice& TheChoice() {
  static Choice choice;
  return choice;
}

std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? value : "";
}

bool PlainName(const std::string& s) {
  if (s.empty() || s.size() > 63) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) return false;
  return true;
}

}  // namespace

void SetSecurity(const std::string& dir, const std::string& role) {
  Choice& c = TheChoice();
  std::lock_guard lock(c.mutex);
  if (!dir.empty()) c.dir = dir;
  if (!role.empty()) c.role = role;
}

void SetDefaultIdentity(const std::string& role) {
  Choice& c = TheChoice();
  std::lock_guard lock(c.mutex);
  c.default_role = role;
}

std::optional<SecurityIdentity> CurrentSecurity() {
  Choice& c = TheChoice();
  std::lock_guard lock(c.mutex);
  SecurityIdentity id;
  id.dir = !c.dir.empty() ? c.dir : Env("APPRENTICE_DDS_SECURITY");
  if (id.dir.empty()) return std::nullopt;
  id.role = !c.role.empty() ? c.role : Env("APPRENTICE_DDS_IDENTITY");
  if (id.role.empty()) id.role = c.default_role;
  if (id.role.empty())
    throw Error(ErrorCode::kConfig,
                "DDS Security is on (" + id.dir +
                    ") but this process has no identity: give --identity ROLE or "
                    "$APPRENTICE_DDS_IDENTITY");
  if (!PlainName(id.role))
    throw Error(ErrorCode::kConfig, "DDS Security identity '" + id.role + "': not a role name");
  // Absolute paths: Cyclone resolves file: URIs against its working directory.
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(id.dir, ec);
  if (!ec) id.dir = absolute.string();
  const std::string files[] = {"ca.pem", "governance.p7s", "permissions.p7s", id.role + ".pem",
                               id.role + ".key"};
  for (const std::string& file : files) {
    if (!std::filesystem::exists(std::filesystem::path(id.dir) / file))
      throw Error(ErrorCode::kConfig,
                  "DDS Security: " + id.dir + "/" + file +
                      " is missing (scripts/make_certs.sh RUN_DIR makes RUN_DIR/certs)");
  }
  return id;
}

std::string SecurityPluginDir() {
  const std::string env = Env("APPRENTICE_DDS_SECURITY_PLUGINS");
  return env.empty() ? APPRENTICE_DDS_SECURITY_PLUGIN_DIR : env;
}

void AddSecurityProperties(dds_qos_t* qos, const SecurityIdentity& identity) {
  const std::string file = "file:" + identity.dir + "/";
  const std::string plugins = SecurityPluginDir() + "/";
  // Every one of these is required once any dds.sec property is set (Cyclone rejects the
  // participant otherwise). The permissions CA is the run CA that also signs identities.
  dds_qset_prop(qos, "dds.sec.auth.library.path", (plugins + "libdds_security_auth.so").c_str());
  dds_qset_prop(qos, "dds.sec.auth.library.init", "init_authentication");
  dds_qset_prop(qos, "dds.sec.auth.library.finalize", "finalize_authentication");
  dds_qset_prop(qos, "dds.sec.crypto.library.path",
                (plugins + "libdds_security_crypto.so").c_str());
  dds_qset_prop(qos, "dds.sec.crypto.library.init", "init_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.finalize", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.access.library.path", (plugins + "libdds_security_ac.so").c_str());
  dds_qset_prop(qos, "dds.sec.access.library.init", "init_access_control");
  dds_qset_prop(qos, "dds.sec.access.library.finalize", "finalize_access_control");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", (file + "ca.pem").c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", (file + identity.role + ".pem").c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", (file + identity.role + ".key").c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", (file + "ca.pem").c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", (file + "governance.p7s").c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", (file + "permissions.p7s").c_str());
}

}  // namespace apprentice::dds
