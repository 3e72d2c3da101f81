#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "sim/actions.h"

using cdas::ActionTable;
using cdas::Grid;

namespace {
std::set<std::pair<int, int>> cells_rc(const ActionTable& t, int id) {
  std::set<std::pair<int, int>> out;
  for (int c : t.cells(id)) out.insert({t.grid().row(c), t.grid().col(c)});
  return out;
}
std::set<std::pair<int, int>> rc_list(std::initializer_list<std::pair<int, int>> l) { return {l.begin(), l.end()}; }
std::set<std::pair<int, int>> row_span(int row, int c0, int c1) {
  std::set<std::pair<int, int>> s;
  for (int c = c0; c <= c1; ++c) s.insert({row, c});
  return s;
}
std::set<std::pair<int, int>> col_span(int col, int r0, int r1) {
  std::set<std::pair<int, int>> s;
  for (int r = r0; r <= r1; ++r) s.insert({r, col});
  return s;
}
std::set<std::pair<int, int>> unite(std::initializer_list<std::set<std::pair<int, int>>> parts) {
  std::set<std::pair<int, int>> s;
  for (const auto& p : parts) s.insert(p.begin(), p.end());
  return s;
}
}  // namespace

TEST(Actions, CountsMatchThePaper) {
  EXPECT_EQ(ActionTable(Grid{1, 16}, 3).size(), 30);
  EXPECT_EQ(ActionTable(Grid{8, 8}, 3).size(), 224);
  EXPECT_EQ(ActionTable(Grid{16, 16}, 3).size(), 960);
}

TEST(Actions, OneDimensionalLooksEastAndWest) {
  const ActionTable t(Grid{1, 16}, 3);
  for (int l = 0; l < 16; ++l) {
    const int east = t.id_of(l, cdas::kPlusCol), west = t.id_of(l, cdas::kMinusCol);
    EXPECT_EQ(t.id_of(l, cdas::kPlusRow), -1);
    EXPECT_EQ(t.id_of(l, cdas::kMinusRow), -1);
    if (l == 15) {
      EXPECT_EQ(east, -1);
    } else {
      std::vector<int> expect;
      for (int c = l + 1; c <= std::min(15, l + 3); ++c) expect.push_back(c);
      std::vector<int> got(t.cells(east).begin(), t.cells(east).end());
      EXPECT_EQ(got, expect) << "east from " << l;
    }
    if (l == 0) {
      EXPECT_EQ(west, -1);
    } else {
      std::set<int> expect;
      for (int c = std::max(0, l - 3); c <= l - 1; ++c) expect.insert(c);
      std::set<int> got(t.cells(west).begin(), t.cells(west).end());
      EXPECT_EQ(got, expect) << "west from " << l;
    }
  }
}

TEST(Actions, InteriorWedgesInEveryDirection) {
  const ActionTable t(Grid{8, 8}, 3);
  const int cell = t.grid().index(4, 4);
  EXPECT_EQ(cells_rc(t, t.id_of(cell, 0)), unite({row_span(5, 3, 4), row_span(6, 2, 5), row_span(7, 1, 6)}));
  EXPECT_EQ(cells_rc(t, t.id_of(cell, 1)), unite({col_span(5, 4, 5), col_span(6, 3, 6), col_span(7, 2, 7)}));
  EXPECT_EQ(cells_rc(t, t.id_of(cell, 2)), unite({row_span(3, 4, 5), row_span(2, 3, 6), row_span(1, 2, 7)}));
  EXPECT_EQ(cells_rc(t, t.id_of(cell, 3)), unite({col_span(3, 3, 4), col_span(2, 2, 5), col_span(1, 1, 6)}));
  for (int d = 0; d < 4; ++d) EXPECT_EQ(t.cells(t.id_of(cell, d)).size, 12);
}

TEST(Actions, CornerWedgesAreClipped) {
  const ActionTable t(Grid{8, 8}, 3);
  EXPECT_EQ(t.id_of(0, cdas::kMinusRow), -1);
  EXPECT_EQ(t.id_of(0, cdas::kMinusCol), -1);
  EXPECT_EQ(cells_rc(t, t.id_of(0, 0)), rc_list({{1, 0}, {2, 0}, {2, 1}, {3, 0}, {3, 1}, {3, 2}}));
  EXPECT_EQ(cells_rc(t, t.id_of(0, 1)),
            rc_list({{0, 1}, {1, 1}, {0, 2}, {1, 2}, {2, 2}, {0, 3}, {1, 3}, {2, 3}, {3, 3}}));
  const int far = t.grid().index(7, 7);
  EXPECT_EQ(t.id_of(far, cdas::kPlusRow), -1);
  EXPECT_EQ(t.id_of(far, cdas::kPlusCol), -1);
  EXPECT_EQ(cells_rc(t, t.id_of(far, 2)), rc_list({{6, 7}, {5, 6}, {5, 7}, {4, 5}, {4, 6}, {4, 7}}));
}

TEST(Actions, StableIdsAndMasks) {
  const ActionTable t(Grid{8, 8}, 3);
  int prev_cell = -1, prev_dir = -1;
  std::set<std::vector<float>> masks;
  for (int id = 0; id < t.size(); ++id) {
    const auto& a = t.action(id);
    EXPECT_TRUE(a.cell > prev_cell || (a.cell == prev_cell && a.dir > prev_dir)) << "ids ordered by cell, dir";
    EXPECT_EQ(t.id_of(a.cell, a.dir), id);
    prev_cell = a.cell;
    prev_dir = a.dir;
    const auto m = t.mask(id);
    EXPECT_EQ(std::count(m.begin(), m.end(), 1.0f), t.cells(id).size);
    masks.insert(m);
    EXPECT_GT(t.cells(id).size, 0);
  }
  EXPECT_EQ(masks.size(), 224u);  // every 8x8 mask is unique
  std::set<std::vector<float>> masks1d;
  const ActionTable t1(Grid{1, 16}, 3);
  for (int id = 0; id < t1.size(); ++id) masks1d.insert(t1.mask(id));
  EXPECT_EQ(masks1d.size(), 18u);
}
