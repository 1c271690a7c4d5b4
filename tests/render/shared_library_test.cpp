// The run-time loading of the render layer's libraries: what a missing library or symbol says,
// and that the tables are filled from the libraries the build found.
#include "render/shared_library.h"

#include <gtest/gtest.h>

#include <string>

#include "render/error.h"
#include "render/gl_api.h"
#include "render/libav_api.h"

namespace gesturelab::render {
namespace {

TEST(SharedLibraryTest, AMissingLibraryIsNamedWithItsComponent) {
  try {
    detail::SharedLibrary lib("libgesturelab-no-such-library.so.7", "OSMesa");
    FAIL() << "a library that does not exist was opened";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.subject(), "OSMesa");
    EXPECT_NE(e.message().find("cannot load libgesturelab-no-such-library.so.7"), std::string::npos)
        << e.what();
  }
}

TEST(SharedLibraryTest, AMissingSymbolIsNamedWithItsLibrary) {
  const detail::SharedLibrary libc("libc.so.6", "libc");
  EXPECT_NE(libc.symbol("malloc"), nullptr);
  try {
    libc.symbol("gesturelab_no_such_function");
    FAIL() << "a symbol that does not exist was found";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.subject(), "libc");
    EXPECT_NE(e.message().find("libc.so.6 has no symbol 'gesturelab_no_such_function'"),
              std::string::npos)
        << e.what();
  }
}

TEST(SharedLibraryTest, LoadingFillsEveryEntryOfBothTables) {
  gl_api::load();
  libav_api::load();
  // Here every listed name is already the macro for its table entry.
#define EXPECT_LOADED(name) EXPECT_NE(name, nullptr) << #name;
  GESTURELAB_GL_FUNCTIONS(EXPECT_LOADED)
#undef EXPECT_LOADED
#define EXPECT_LOADED(library, name) EXPECT_NE(name, nullptr) << #library "." #name;
  GESTURELAB_LIBAV_FUNCTIONS(EXPECT_LOADED)
#undef EXPECT_LOADED
}

}  // namespace
}  // namespace gesturelab::render
