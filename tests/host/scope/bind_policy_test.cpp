// Where the scope may listen: loopback by default, anything else only with the flag and a token.
#include <gtest/gtest.h>

#include "scope/bind_policy.hpp"
#include "spec/input_error.hpp"

namespace {

using obsctl::InputError;
using namespace obsctl::scope;

TEST(BindPolicy, LoopbackAddresses) {
  EXPECT_TRUE(isLoopback("127.0.0.1"));
  EXPECT_TRUE(isLoopback("127.1.2.3"));
  EXPECT_TRUE(isLoopback("::1"));
  EXPECT_TRUE(isLoopback("localhost"));
  EXPECT_FALSE(isLoopback("0.0.0.0"));
  EXPECT_FALSE(isLoopback("192.168.1.10"));
  EXPECT_FALSE(isLoopback("::"));
  EXPECT_FALSE(isLoopback("128.0.0.1"));
  EXPECT_FALSE(isLoopback("localhost.example.com"));
}

TEST(BindPolicy, NonLoopbackNeedsTheFlagAndAToken) {
  BindRequest r;
  r.host = "0.0.0.0";
  EXPECT_THROW(checkBind(r), InputError);
  r.allowRemote = true;
  EXPECT_THROW(checkBind(r), InputError);  // flag without token
  r.allowRemote = false;
  r.token = "0123456789abcdef";
  EXPECT_THROW(checkBind(r), InputError);  // token without flag
  r.allowRemote = true;
  EXPECT_NO_THROW(checkBind(r));
  r.token = "short";
  EXPECT_THROW(checkBind(r), InputError);
  BindRequest local;
  EXPECT_NO_THROW(checkBind(local));
  try {
    r.token.clear();
    checkBind(r);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--scope");
    EXPECT_NE(std::string(e.what()).find("--scope-allow-remote and --scope-token"), std::string::npos);
  }
}

TEST(BindPolicy, ListenAddresses) {
  auto r = parseListenAddress("127.0.0.1:8150");
  EXPECT_EQ(r.host, "127.0.0.1");
  EXPECT_EQ(r.port, 8150);
  r = parseListenAddress("[::1]:0");
  EXPECT_EQ(r.host, "::1");
  EXPECT_EQ(r.port, 0);
  r = parseListenAddress("9000");
  EXPECT_EQ(r.host, "127.0.0.1");
  EXPECT_EQ(r.port, 9000);
  for (const char* bad : {"", "host:", "127.0.0.1:70000", "127.0.0.1:-1", "1.2.3.4:80x", "[::1]80", "[::1"})
    EXPECT_THROW(parseListenAddress(bad), InputError) << bad;
}

TEST(BindPolicy, Tokens) {
  EXPECT_TRUE(tokenMatches("0123456789abcdef", "0123456789abcdef"));
  EXPECT_FALSE(tokenMatches("0123456789abcdeF", "0123456789abcdef"));
  EXPECT_FALSE(tokenMatches("0123456789abcde", "0123456789abcdef"));
  EXPECT_FALSE(tokenMatches("0123456789abcdef0", "0123456789abcdef"));
  EXPECT_FALSE(tokenMatches("", "0123456789abcdef"));
}

}  // namespace
