#include "client/web/listen_address.h"

#include <gtest/gtest.h>

namespace fleetslam::web {
namespace {

TEST(ListenAddressTest, HostAndPort) {
  const auto a = ParseListenAddress("127.0.0.1:8080", "--listen");
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 8080);
  const auto any = ParseListenAddress("localhost:0", "--listen");
  ASSERT_TRUE(any.ok());
  EXPECT_EQ(any->host, "localhost");
  EXPECT_EQ(any->port, 0);
}

TEST(ListenAddressTest, Ipv6InBrackets) {
  const auto a = ParseListenAddress("[::1]:9000", "--listen");
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->host, "::1");
  EXPECT_EQ(a->port, 9000);
  EXPECT_FALSE(ParseListenAddress("::1:9000", "--listen").ok());
  EXPECT_FALSE(ParseListenAddress("[::1]9000", "--listen").ok());
}

TEST(ListenAddressTest, BadAddressesNameTheOption) {
  for (const char* bad : {"", "8080", ":8080", "127.0.0.1", "127.0.0.1:", "127.0.0.1:http", "127.0.0.1:65536",
                          "127.0.0.1:-1", "127.0.0.1:123456", "host name:80", "a/b:80"}) {
    const auto a = ParseListenAddress(bad, "--listen");
    ASSERT_FALSE(a.ok()) << bad;
    EXPECT_EQ(a.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(a.status().message().find("--listen"), std::string::npos) << a.status().ToString();
  }
  EXPECT_TRUE(ParseListenAddress("0.0.0.0:65535", "--listen").ok());
}

}  // namespace
}  // namespace fleetslam::web
