// HTML escaping: every character that could end a text run or an attribute value, either quote;
// the builder's tags, attributes, text and raw markup.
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

TEST(HtmlBuilderTest, EscapesTextAndAttributeValuesAndWritesNothingElse) {
  HtmlBuilder h;
  h.open("a", {{"href", "/x?a=1&b=\"2\""}, {"title", "it's <b>"}}).text("1 < 2 & 3").close("a");
  EXPECT_EQ(h.str(),
            "<a href=\"/x?a=1&amp;b=&quot;2&quot;\" title=\"it&#39;s &lt;b&gt;\">1 &lt; 2 &amp; "
            "3</a>");
  HtmlBuilder e;
  e.element("td", "<script>").empty("line", {{"x1", "0"}}).open("p").close("p");
  EXPECT_EQ(e.str(), "<td>&lt;script&gt;</td><line x1=\"0\"/><p></p>");
}

TEST(HtmlBuilderTest, RawMarkupPassesAndRowsEscapeEachCell) {
  HtmlBuilder h;
  h.raw("<!doctype html>").row("th", {"a", "b&c"}).row("td", {}).raw("\n");
  EXPECT_EQ(h.str(), "<!doctype html><tr><th>a</th><th>b&amp;c</th></tr><tr></tr>\n");
  EXPECT_EQ(h.take(), "<!doctype html><tr><th>a</th><th>b&amp;c</th></tr><tr></tr>\n");
}

}  // namespace
}  // namespace gesturelab::base
