// HTML escaping: every character that could end a text run or an attribute value, either quote.
#include "base/html.h"

#include <gtest/gtest.h>

#include <string>

namespace gesturelab::base {
namespace {

TEST(HtmlEscapeTest, ReplacesTheFiveSpecialCharacters) {
  EXPECT_EQ(htmlEscape("a&b<c>d\"e'f"), "a&amp;b&lt;c&gt;d&quot;e&#39;f");
  EXPECT_EQ(htmlEscape("<script>alert('x')</script>"),
            "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;");
}

TEST(HtmlEscapeTest, LeavesEverythingElseAsItIs) {
  const std::string plain =
      "P-01 \xC3\xA9t\xC3\xA9 2026-12-16T10:00:00Z / 3";  // UTF-8 passes through
  EXPECT_EQ(htmlEscape(plain), plain);
  EXPECT_EQ(htmlEscape(""), "");
}

}  // namespace
}  // namespace gesturelab::base
