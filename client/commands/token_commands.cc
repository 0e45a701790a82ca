// `fleetslam token add|revoke|list --file FILE`: the server's tokens file (core/security/token_store.h,
// docs/security.md). No server is involved: edit the file, then SIGHUP the server to reload it.
#include <cstdio>
#include <ctime>
#include <iostream>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "core/security/token_store.h"

namespace fleetslam::cli {
namespace {

// The file, or an empty store when it does not exist yet (token add creates it).
StatusOr<TokenStore> LoadOrEmpty(const std::string& path, bool must_exist) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) {
    if (must_exist) return NotFound("tokens file " + path + " cannot be read");
    return TokenStore();
  }
  std::fclose(f);
  return TokenStore::Load(path);
}

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string JoinScope(const std::vector<std::string>& scope) {
  std::string s;
  for (std::size_t i = 0; i < scope.size(); ++i) s += (i ? "," : "") + scope[i];
  return s.empty() ? "-" : s;
}

}  // namespace

int TokenAdd(const Global& g, const TokenOptions& o) {
  const auto role = ParseRole(o.role);
  if (!role)
    return Fail("token add", InvalidArgument("--role: \"" + o.role + "\" is not one of vehicle, viewer, operator"));
  auto store = LoadOrEmpty(o.file, /*must_exist=*/false);
  if (!store.ok()) return Fail("token add", store.status());
  auto token = store->Add(o.name, *role, o.scope, NowUtc());
  if (!token.ok()) return Fail("token add", token.status().WithContext(o.file));
  if (Status saved = store->Save(o.file); !saved.ok()) return Fail("token add", saved);
  if (g.json) {
    PrintJson({{"file", o.file}, {"name", o.name}, {"role", o.role}, {"scope", o.scope}, {"token", *token}});
  } else {
    std::cout << *token << std::endl;
  }
  std::fprintf(stderr,
               "fleetslam: token of \"%s\" (role %s, scope %s) added to %s. It is shown only now (the file keeps its "
               "SHA-256): keep it safe and send it with $FLEETSLAM_TOKEN or --token. A running server takes it on "
               "SIGHUP.\n",
               o.name.c_str(), o.role.c_str(), JoinScope(o.scope).c_str(), o.file.c_str());
  return 0;
}

int TokenRevoke(const Global& g, const TokenOptions& o) {
  auto store = LoadOrEmpty(o.file, /*must_exist=*/true);
  if (!store.ok()) return Fail("token revoke", store.status());
  if (Status revoked = store->Revoke(o.name); !revoked.ok()) return Fail("token revoke", revoked.WithContext(o.file));
  if (Status saved = store->Save(o.file); !saved.ok()) return Fail("token revoke", saved);
  if (g.json) {
    PrintJson({{"file", o.file}, {"revoked", o.name}});
  } else {
    std::printf("revoked \"%s\" in %s (a running server drops it on SIGHUP)\n", o.name.c_str(), o.file.c_str());
  }
  return 0;
}

int TokenList(const Global& g, const TokenOptions& o) {
  auto store = LoadOrEmpty(o.file, /*must_exist=*/true);
  if (!store.ok()) return Fail("token list", store.status());
  if (g.json) {
    nlohmann::json entries = nlohmann::json::array();
    for (const TokenEntry& e : store->entries()) {
      entries.push_back({{"name", e.name},
                         {"role", RoleName(e.role)},
                         {"scope", e.scope},
                         {"sha256", ToHex(e.sha256)},
                         {"created", e.created}});
    }
    PrintJson({{"file", o.file}, {"tokens", entries}});
    return 0;
  }
  std::printf("%-24s %-9s %-28s %-21s %s\n", "NAME", "ROLE", "SCOPE", "CREATED", "SHA256");
  for (const TokenEntry& e : store->entries()) {
    std::printf("%-24s %-9s %-28s %-21s %.12s...\n", e.name.c_str(), RoleName(e.role), JoinScope(e.scope).c_str(),
                e.created.empty() ? "-" : e.created.c_str(), ToHex(e.sha256).c_str());
  }
  return 0;
}

}  // namespace fleetslam::cli
