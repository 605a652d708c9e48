#include <catch2/catch.hpp>

#include "reporting/markdown.h"

namespace tb::testing {
namespace {

using namespace tb::reporting;

TEST_CASE("MarkdownCell escapes the pipe and flattens line breaks", "[reporting][markdown]") {
  CHECK(MarkdownCell("a|b") == "a\\|b");
  CHECK(MarkdownCell("two\nlines\r") == "two lines ");
  CHECK(MarkdownCell("plain `code` *em*") == "plain `code` *em*");
  CHECK(MarkdownCell("").empty());
}

TEST_CASE("MarkdownTable renders a pipe table with per-column alignment", "[reporting][markdown]") {
  MarkdownTable t;
  t.header = {"scene", "tested", "rate"};
  t.align = {Align::kNone, Align::kRight, Align::kRight};
  t.rows = {{"cup", "10", "0.5"}, {"**all**", "10"}};
  CHECK(t.Render() ==
        "| scene | tested | rate |\n"
        "|---|--:|--:|\n"
        "| cup | 10 | 0.5 |\n"
        "| **all** | 10 |  |\n");
}

TEST_CASE("MarkdownTable without alignments left-aligns and drops cells beyond the header", "[reporting][markdown]") {
  MarkdownTable t;
  t.header = {"metric", "value"};
  t.rows = {{"`a`", "1", "extra"}};
  CHECK(t.Render() == "| metric | value |\n|---|---|\n| `a` | 1 |\n");
}

}  // namespace
}  // namespace tb::testing
