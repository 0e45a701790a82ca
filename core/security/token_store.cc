#include "core/security/token_store.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "core/common/identifier.h"

namespace fleetslam {
namespace {

Principal ToPrincipal(const TokenEntry& e, const char* authenticated_by) {
  return Principal{e.name, e.role, e.scope, authenticated_by};
}

bool FromHex(const std::string& hex, std::array<unsigned char, 32>* out) {
  if (hex.size() != 64) return false;
  const auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < 32; ++i) {
    const int hi = nibble(hex[2 * i]), lo = nibble(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    (*out)[i] = static_cast<unsigned char>(hi * 16 + lo);
  }
  return true;
}

std::string Where(const std::string& file, const YAML::Node& node, const std::string& key) {
  const YAML::Mark mark = node.Mark();
  return file + (mark.line >= 0 ? ":" + std::to_string(mark.line + 1) : std::string()) + ": " + key;
}

}  // namespace

std::array<unsigned char, 32> Sha256(const std::string& data) {
  std::array<unsigned char, 32> digest{};
  unsigned int length = 0;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok = ctx && EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1 &&
                  EVP_DigestUpdate(ctx, data.data(), data.size()) == 1 &&
                  EVP_DigestFinal_ex(ctx, digest.data(), &length) == 1 && length == digest.size();
  EVP_MD_CTX_free(ctx);
  if (!ok) std::abort();  // SHA-256 cannot fail short of a broken libcrypto: nothing may pass unhashed
  return digest;
}

std::string ToHex(const std::array<unsigned char, 32>& digest) {
  static const char kDigits[] = "0123456789abcdef";
  std::string hex;
  for (unsigned char b : digest) {
    hex += kDigits[b >> 4];
    hex += kDigits[b & 15];
  }
  return hex;
}

StatusOr<std::string> GenerateToken() {
  std::array<unsigned char, 32> bytes{};
  if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) {
    return Internal("OpenSSL RAND_bytes failed: no token generated");
  }
  return "fst_" + ToHex(bytes);
}

Status ValidateScope(Role role, const std::vector<std::string>& scope) {
  switch (role) {
    case Role::kOperator:
      if (!scope.empty()) return InvalidArgument("scope: an operator may do everything and takes no scope");
      return Status::Ok();
    case Role::kVehicle:
      if (scope.empty()) return InvalidArgument("scope: a vehicle needs at least one vehicle-id prefix");
      for (const std::string& prefix : scope) {
        FLEETSLAM_RETURN_IF_ERROR(ValidateIdentifier("scope (a vehicle-id prefix)", prefix));
      }
      return Status::Ok();
    case Role::kViewer:
      if (scope.empty()) return InvalidArgument("scope: a viewer needs at least one map id, or \"*\" for every map");
      for (const std::string& map_id : scope) {
        if (map_id != kAllMaps) FLEETSLAM_RETURN_IF_ERROR(ValidateIdentifier("scope (a map id or \"*\")", map_id));
      }
      return Status::Ok();
  }
  return InvalidArgument("role: unknown");
}

StatusOr<TokenStore> TokenStore::Parse(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return InvalidArgument(file + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  TokenStore store;
  if (root.IsNull()) return store;  // an empty file: no principals
  if (!root.IsMap()) return InvalidArgument(file + ": a tokens file is a mapping with the key `tokens`");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "tokens") return InvalidArgument(Where(file, kv.first, key) + ": unknown key (known here: tokens)");
  }
  const YAML::Node tokens = root["tokens"];
  if (!tokens || tokens.IsNull()) return store;
  if (!tokens.IsSequence()) return InvalidArgument(Where(file, tokens, "tokens") + ": must be a list");
  std::set<std::string> names;
  try {
    for (std::size_t i = 0; i < tokens.size(); ++i) {
      const YAML::Node item = tokens[i];
      const std::string at = "tokens[" + std::to_string(i) + "]";
      if (!item.IsMap()) return InvalidArgument(Where(file, item, at) + ": must be a mapping");
      static const std::set<std::string> kKeys = {"name", "role", "scope", "sha256", "created"};
      for (const auto& kv : item) {
        const std::string key = kv.first.as<std::string>();
        if (kKeys.count(key) == 0) {
          return InvalidArgument(Where(file, kv.first, at + "." + key) +
                                 ": unknown key (known here: created, name, role, scope, sha256)");
        }
      }
      for (const char* required : {"name", "role", "sha256"}) {
        if (!item[required] || !item[required].IsScalar()) {
          return InvalidArgument(Where(file, item, at + "." + required) + ": required");
        }
      }
      TokenEntry e;
      e.name = item["name"].as<std::string>();
      if (Status s = ValidateIdentifier("name", e.name); !s.ok()) {
        return InvalidArgument(Where(file, item["name"], at + ".") + s.message());
      }
      if (!names.insert(e.name).second) {
        return InvalidArgument(Where(file, item["name"], at + ".name") + ": \"" + e.name + "\" appears twice");
      }
      const std::string role = item["role"].as<std::string>();
      const auto parsed_role = ParseRole(role);
      if (!parsed_role) {
        return InvalidArgument(Where(file, item["role"], at + ".role") + ": \"" + role +
                               "\" is not one of vehicle, viewer, operator");
      }
      e.role = *parsed_role;
      if (const YAML::Node scope = item["scope"]; scope && !scope.IsNull()) {
        if (scope.IsScalar()) {
          e.scope.push_back(scope.as<std::string>());
        } else if (scope.IsSequence()) {
          for (const auto& s : scope) e.scope.push_back(s.as<std::string>());
        } else {
          return InvalidArgument(Where(file, scope, at + ".scope") + ": must be a list of strings");
        }
      }
      if (Status s = ValidateScope(e.role, e.scope); !s.ok()) {
        return InvalidArgument(Where(file, item["scope"] ? item["scope"] : item, at + ".") + s.message());
      }
      const std::string hash = item["sha256"].as<std::string>();
      if (!FromHex(hash, &e.sha256)) {
        return InvalidArgument(Where(file, item["sha256"], at + ".sha256") +
                               ": must be 64 lowercase hex digits (the SHA-256 of the token)");
      }
      if (item["created"]) e.created = item["created"].as<std::string>();
      store.entries_.push_back(std::move(e));
    }
  } catch (const YAML::Exception& e) {
    return InvalidArgument(file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return store;
}

StatusOr<TokenStore> TokenStore::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound("tokens file " + path + " cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

std::string TokenStore::Serialize() const {
  std::string out =
      "# fleetslam tokens file (docs/security.md): written by `fleetslam token add|revoke`. Only the SHA-256 of each\n"
      "# token is kept; the token itself was printed once when it was added.\n";
  if (entries_.empty()) return out + "tokens: []\n";
  out += "tokens:\n";
  for (const TokenEntry& e : entries_) {
    out += "  - name: \"" + e.name + "\"\n";
    out += std::string("    role: ") + RoleName(e.role) + "\n";
    if (!e.scope.empty()) {
      out += "    scope: [";
      for (std::size_t i = 0; i < e.scope.size(); ++i) out += (i ? ", \"" : "\"") + e.scope[i] + "\"";
      out += "]\n";
    }
    out += "    sha256: " + ToHex(e.sha256) + "\n";
    if (!e.created.empty()) out += "    created: \"" + e.created + "\"\n";
  }
  return out;
}

Status TokenStore::Save(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    const mode_t old_mask = umask(077);
    std::ofstream out(tmp, std::ios::trunc);
    umask(old_mask);
    if (!out) return Internal("tokens file " + tmp + " cannot be written");
    out << Serialize();
    out.flush();
    if (!out) return Internal("tokens file " + tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Internal("tokens file " + path + " cannot be replaced");
  }
  return Status::Ok();
}

std::optional<Principal> TokenStore::FindByToken(const std::string& token) const {
  const auto digest = Sha256(token);
  const TokenEntry* found = nullptr;
  for (const TokenEntry& e : entries_) {
    // Every entry is compared, in constant time each: no early exit.
    const bool equal = CRYPTO_memcmp(digest.data(), e.sha256.data(), digest.size()) == 0;
    if (equal && !found) found = &e;
  }
  if (!found) return std::nullopt;
  return ToPrincipal(*found, "token");
}

std::optional<Principal> TokenStore::FindByName(const std::string& name) const {
  for (const TokenEntry& e : entries_) {
    if (e.name == name) return ToPrincipal(e, "certificate");
  }
  return std::nullopt;
}

StatusOr<std::string> TokenStore::Add(const std::string& name, Role role, const std::vector<std::string>& scope,
                                      const std::string& created) {
  FLEETSLAM_RETURN_IF_ERROR(ValidateIdentifier("name", name));
  FLEETSLAM_RETURN_IF_ERROR(ValidateScope(role, scope));
  for (const TokenEntry& e : entries_) {
    if (e.name == name) return AlreadyExists("name \"" + name + "\" is already in the tokens file (revoke it first)");
  }
  FLEETSLAM_ASSIGN_OR_RETURN(std::string token, GenerateToken());
  TokenEntry e;
  e.name = name;
  e.role = role;
  e.scope = scope;
  e.sha256 = Sha256(token);
  e.created = created;
  entries_.push_back(std::move(e));
  return token;
}

Status TokenStore::Revoke(const std::string& name) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->name == name) {
      entries_.erase(it);
      return Status::Ok();
    }
  }
  return NotFound("name \"" + name + "\" is not in the tokens file");
}

}  // namespace fleetslam
