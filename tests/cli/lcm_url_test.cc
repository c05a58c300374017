// cli/lcm_url.h: what dlc launch reads from an LCM provider URL.

#include "cli/lcm_url.h"

#include <cstdlib>

#include <gtest/gtest.h>

namespace dlc {
namespace {

TEST(LcmUrlTest, MulticastUrlsNeedAMulticastRoute) {
  EXPECT_TRUE(IsMulticastUrl(""));  // LCM's default provider is udpm
  EXPECT_TRUE(IsMulticastUrl("udpm://239.255.76.67:7667?ttl=0"));
  EXPECT_TRUE(IsMulticastUrl("mpudpm://239.255.76.67:7667?ttl=0"));
  EXPECT_FALSE(IsMulticastUrl("memq://"));
  EXPECT_FALSE(IsMulticastUrl("file:///tmp/log?mode=w"));
  EXPECT_FALSE(IsMulticastUrl("tcpq://localhost:7700"));
}

TEST(LcmUrlTest, UdpmPortIsTheUrlsPortOrLcmsDefault) {
  EXPECT_EQ(UdpmPort("udpm://239.255.76.67:7667?ttl=0"), 7667);
  EXPECT_EQ(UdpmPort("udpm://239.255.76.68:7701"), 7701);
  EXPECT_EQ(UdpmPort("udpm://239.255.76.68"), 7667);
  EXPECT_EQ(UdpmPort("memq://"), -1);
  EXPECT_EQ(UdpmPort("mpudpm://239.255.76.67:7667"), -1);  // many ports: not one to wait on

  const char* saved = std::getenv("LCM_DEFAULT_URL");
  const std::string restore = saved != nullptr ? saved : "";
  ::unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(UdpmPort(""), 7667);
  ::setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:7999?ttl=0", 1);
  EXPECT_EQ(UdpmPort(""), 7999);
  if (saved != nullptr) {
    ::setenv("LCM_DEFAULT_URL", restore.c_str(), 1);
  } else {
    ::unsetenv("LCM_DEFAULT_URL");
  }
}

}  // namespace
}  // namespace dlc
