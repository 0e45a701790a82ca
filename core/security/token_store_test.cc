#include "core/security/token_store.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fleetslam {
namespace {

TEST(TokenStoreTest, Sha256MatchesTheKnownDigest) {
  EXPECT_EQ(ToHex(Sha256("test")), "9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08");
  EXPECT_EQ(ToHex(Sha256("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(TokenStoreTest, GeneratedTokensAreLongAndDistinct) {
  const auto a = GenerateToken();
  const auto b = GenerateToken();
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->size(), 4u + 64u);
  EXPECT_EQ(a->rfind("fst_", 0), 0u);
  EXPECT_NE(*a, *b);
}

TEST(TokenStoreTest, ParsesEntriesAndFindsThePrincipalByTokenAndByName) {
  const auto store = TokenStore::Parse(
      "tokens:\n"
      "  - name: fleet-a\n    role: vehicle\n    scope: [car-a-, car-b]\n"
      "    sha256: 9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08\n"
      "  - name: ops\n    role: operator\n"
      "    sha256: e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855\n    created: '2026-12-22'\n",
      "t.yaml");
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  ASSERT_EQ(store->entries().size(), 2u);
  const auto p = store->FindByToken("test");
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->name, "fleet-a");
  EXPECT_EQ(p->role, Role::kVehicle);
  EXPECT_EQ(p->scope, (std::vector<std::string>{"car-a-", "car-b"}));
  EXPECT_EQ(p->authenticated_by, "token");
  EXPECT_FALSE(store->FindByToken("Test").has_value());
  EXPECT_FALSE(store->FindByToken("test ").has_value());
  EXPECT_EQ(store->FindByToken("")->name, "ops");  // the hash of "" was stored: it matches, nothing special
  const auto by_name = store->FindByName("ops");
  ASSERT_TRUE(by_name.has_value());
  EXPECT_EQ(by_name->role, Role::kOperator);
  EXPECT_EQ(by_name->authenticated_by, "certificate");
  EXPECT_FALSE(store->FindByName("nobody").has_value());
}

TEST(TokenStoreTest, BadFilesNameTheEntryAndTheKey) {
  const std::string hash = "9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08";
  struct Case {
    std::string yaml;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"tokens:\n  - name: a\n    role: admin\n    sha256: " + hash + "\n",
       "t.yaml:3: tokens[0].role: \"admin\" is not one of"},
      {"tokens:\n  - name: a\n    role: operator\n    sha256: abc\n", "tokens[0].sha256: must be 64 lowercase hex"},
      {"tokens:\n  - name: a\n    role: operator\n    sha256: " + std::string(64, 'G') + "\n", "tokens[0].sha256"},
      {"tokens:\n  - name: a\n    role: vehicle\n    sha256: " + hash + "\n",
       "a vehicle needs at least one vehicle-id prefix"},
      {"tokens:\n  - name: a\n    role: viewer\n    sha256: " + hash + "\n", "a viewer needs at least one map id"},
      {"tokens:\n  - name: a\n    role: operator\n    scope: [x]\n    sha256: " + hash + "\n", "takes no scope"},
      {"tokens:\n  - name: a\n    role: operator\n    sha256: " + hash +
           "\n  - name: a\n    role: operator\n    sha256: " + hash + "\n",
       "tokens[1].name: \"a\" appears twice"},
      {"tokens:\n  - name: a\n    role: operator\n    sha: " + hash + "\n", "tokens[0].sha: unknown key"},
      {"tokens:\n  - role: operator\n    sha256: " + hash + "\n", "tokens[0].name: required"},
      {"tokens:\n  - name: 'bad name'\n    role: operator\n    sha256: " + hash + "\n", "tokens[0].name"},
      {"tokenz: []\n", "tokenz: unknown key"},
      {"tokens: {a: 1}\n", "tokens: must be a list"},
      {"tokens: [\n", "YAML syntax error"},
  };
  for (const Case& c : cases) {
    const auto store = TokenStore::Parse(c.yaml, "t.yaml");
    ASSERT_FALSE(store.ok()) << c.yaml;
    EXPECT_EQ(store.status().code(), StatusCode::kInvalidArgument) << c.yaml;
    EXPECT_NE(store.status().message().find(c.expected), std::string::npos)
        << c.yaml << "\n-> " << store.status().message();
  }
}

TEST(TokenStoreTest, AddKeepsOnlyTheHashAndSaveLoadRevokeRoundTrip) {
  TokenStore store;
  const auto token = store.Add("car-1", Role::kVehicle, {"car-1"}, "2026-12-22T07:00:00Z");
  ASSERT_TRUE(token.ok()) << token.status().ToString();
  EXPECT_EQ(store.Add("car-1", Role::kOperator, {}, "").status().code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(store.Add("v", Role::kViewer, {}, "").status().code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(store.Add("viewer", Role::kViewer, {"*"}, "").ok());

  char tmpl[] = "/tmp/fleetslam_tokens_XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  const std::string path = dir + "/tokens.yaml";
  ASSERT_TRUE(store.Save(path).ok());
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find(*token), std::string::npos) << "the token itself must never be written";
  EXPECT_NE(text.find(ToHex(Sha256(*token))), std::string::npos);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 077, 0u) << "the tokens file must be readable by its owner only";

  auto loaded = TokenStore::Load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  ASSERT_EQ(loaded->entries().size(), 2u);
  EXPECT_EQ(loaded->FindByToken(*token)->name, "car-1");
  EXPECT_EQ(loaded->entries()[1].scope, std::vector<std::string>{"*"});
  ASSERT_TRUE(loaded->Revoke("car-1").ok());
  EXPECT_EQ(loaded->Revoke("car-1").code(), StatusCode::kNotFound);
  EXPECT_FALSE(loaded->FindByToken(*token).has_value());
  EXPECT_EQ(TokenStore::Load(dir + "/missing.yaml").status().code(), StatusCode::kNotFound);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fleetslam
