#include "grid2d.hpp"

#include <algorithm>
#include <climits>
#include <cstdint>

namespace domus::detail {

namespace {
std::uint64_t last_word_mask(const BitGrid& b) { return (b.w % 64) ? (~0ULL >> (64 - b.w % 64)) : ~0ULL; }
std::uint64_t* row(std::vector<std::uint64_t>& a, const BitGrid& b, int y) { return a.data() + static_cast<std::size_t>(y) * b.nw; }

// Row bits moved so that bit x receives cell x + d (d in [-63, 63]); cells outside are 0.
inline std::uint64_t shifted(const std::uint64_t* row, int nw, int j, int d) {
  if (d == 0) return row[j];
  if (d > 0) {
    const std::uint64_t next = j + 1 < nw ? row[j + 1] : 0;
    return (row[j] >> d) | (next << (64 - d));
  }
  const int e = -d;
  const std::uint64_t prev = j > 0 ? row[j - 1] : 0;
  return (row[j] << e) | (prev >> (64 - e));
}

void pass_x(BitGrid& b, int r, bool dilate) {
  b.tmp.resize(b.v.size());
  const std::uint64_t last = last_word_mask(b);
  for (int y = 0; y < b.h; ++y) {
    const std::uint64_t* in = row(b.v, b, y);
    std::uint64_t* out = row(b.tmp, b, y);
    for (int j = 0; j < b.nw; ++j) {
      std::uint64_t acc = in[j];
      for (int d = 1; d <= r; ++d) {
        const std::uint64_t lo = shifted(in, b.nw, j, -d), hi = shifted(in, b.nw, j, d);
        acc = dilate ? (acc | lo | hi) : (acc & lo & hi);
      }
      out[j] = acc;
    }
    out[b.nw - 1] &= last;  // cells beyond w stay empty
  }
  b.v.swap(b.tmp);
}

void pass_y(BitGrid& b, int r, bool dilate) {
  b.tmp.assign(b.v.size(), 0);
  for (int y = 0; y < b.h; ++y) {
    std::uint64_t* out = row(b.tmp, b, y);
    if (!dilate && (y - r < 0 || y + r >= b.h)) continue;  // the window leaves the mask: empty
    const int k0 = std::max(0, y - r), k1 = std::min(b.h - 1, y + r);
    const std::uint64_t* first = row(b.v, b, k0);
    std::copy(first, first + b.nw, out);
    for (int k = k0 + 1; k <= k1; ++k) {
      const std::uint64_t* in = row(b.v, b, k);
      if (dilate)
        for (int j = 0; j < b.nw; ++j) out[j] |= in[j];
      else
        for (int j = 0; j < b.nw; ++j) out[j] &= in[j];
    }
  }
  b.v.swap(b.tmp);
}
}  // namespace

std::size_t BitGrid::count() const {
  std::size_t n = 0;
  for (std::uint64_t word : v) n += static_cast<std::size_t>(__builtin_popcountll(word));
  return n;
}

void BitGrid::close(int r) {
  if (r <= 0 || v.empty()) return;
  pass_x(*this, std::min(r, 63), true);
  pass_y(*this, r, true);
  pass_x(*this, std::min(r, 63), false);
  pass_y(*this, r, false);
}

int GridRuns::find(int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

// The occupied cells of each grid row form runs, joined by unite().
int GridRuns::label(std::vector<int>& at, int W, int H, int reach) {
  runs.clear();
  row_start.assign(static_cast<std::size_t>(H) + 1, 0);
  for (int y = 0; y < H; ++y) {
    row_start[static_cast<std::size_t>(y)] = static_cast<int>(runs.size());
    int* row = at.data() + static_cast<std::size_t>(y) * W;
    for (int x = 0; x < W;) {
      if (row[x] != -2) { ++x; continue; }
      const int x0 = x, id = static_cast<int>(runs.size());
      while (x < W && row[x] == -2) row[x++] = id;
      runs.push_back({x0, x - 1, y});
    }
  }
  row_start[static_cast<std::size_t>(H)] = static_cast<int>(runs.size());
  return unite(H, reach);
}

int GridRuns::label(const BitGrid& g, int reach) {
  runs.clear();
  row_start.assign(static_cast<std::size_t>(g.h) + 1, 0);
  for (int y = 0; y < g.h; ++y) {
    row_start[static_cast<std::size_t>(y)] = static_cast<int>(runs.size());
    const std::uint64_t* row = g.v.data() + static_cast<std::size_t>(y) * g.nw;
    int open = -1;  // start of the run being read, or -1
    for (int j = 0; j < g.nw; ++j) {
      std::uint64_t word = row[j];
      int base = 64 * j;
      // Alternate between the next set bit (a run starts) and the next clear bit (it ends).
      int pos = 0;
      while (pos < 64) {
        if (open < 0) {
          const std::uint64_t rest = pos ? word >> pos : word;
          if (!rest) break;
          pos += __builtin_ctzll(rest);
          open = base + pos;
        } else {
          const std::uint64_t rest = ~(pos ? word >> pos : word) & (pos ? (~0ULL >> pos) : ~0ULL);
          if (!rest) break;
          pos += __builtin_ctzll(rest);
          runs.push_back({open, base + pos - 1, y});
          open = -1;
        }
      }
    }
    if (open >= 0) runs.push_back({open, g.w - 1, y});
  }
  row_start[static_cast<std::size_t>(g.h)] = static_cast<int>(runs.size());
  return unite(g.h, reach);
}

int GridRuns::label_sorted(const std::vector<std::pair<std::int64_t, int>>& sorted, int W, int H,
                           std::vector<int>& run_of) {
  runs.clear();
  row_start.assign(static_cast<std::size_t>(H) + 1, 0);
  std::int64_t prev = -2;
  for (const auto& [key, i] : sorted) {
    const int y = static_cast<int>(key / W), x = static_cast<int>(key % W);
    if (key != prev) {
      if (!runs.empty() && key == prev + 1 && runs.back().y == y) runs.back().x1 = x;
      else runs.push_back({x, x, y});
      prev = key;
    }
    run_of[static_cast<std::size_t>(i)] = static_cast<int>(runs.size()) - 1;
  }
  // row_start[y]: the first run of row y or of a later row
  std::size_t r = 0;
  for (int y = 0; y <= H; ++y) {
    while (r < runs.size() && runs[r].y < y) ++r;
    row_start[static_cast<std::size_t>(y)] = static_cast<int>(r);
  }
  return static_cast<int>(runs.size());
}

// Two runs are joined (union-find) when they lie at most `reach` rows apart and their x
// intervals, one widened by `reach`, overlap - exactly when some cell of one is within `reach`
// of some cell of the other in x and y. That costs a few operations per run instead of the
// (2 reach + 1)^2 neighbours a flood fill visits per cell.
int GridRuns::unite(int H, int reach) {
  parent.resize(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) parent[i] = static_cast<int>(i);
  int n = static_cast<int>(runs.size());
  // Joins run j into the set whose root is ra (a set's root is its lowest run, whatever the
  // order of the joins); returns the root of the union.
  auto join = [&](int ra, int j) {
    const int rb = find(j);
    if (rb == ra) return ra;
    parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    --n;
    return std::min(ra, rb);
  };
  back.resize(static_cast<std::size_t>(std::max(reach, 0)) + 1);
  for (int y = 0; y < H; ++y) {
    const int a0 = row_start[static_cast<std::size_t>(y)], a1 = row_start[static_cast<std::size_t>(y) + 1];
    // Per run of the row, its root is found once and kept through its joins: with the runs
    // before it in the row (at most `reach` apart), then with those of the rows above, up to
    // `reach` back (runs are sorted by x, so one pointer per row pair).
    for (int k = 1; k <= reach && y - k >= 0; ++k) back[static_cast<std::size_t>(k)] = row_start[static_cast<std::size_t>(y - k)];
    for (int a = a0; a < a1; ++a) {
      const Run& A = runs[static_cast<std::size_t>(a)];
      int ra = find(a);
      if (a > a0 && A.x0 - runs[static_cast<std::size_t>(a) - 1].x1 <= reach) ra = join(ra, a - 1);
      for (int k = 1; k <= reach && y - k >= 0; ++k) {
        const int b1 = row_start[static_cast<std::size_t>(y - k) + 1];
        int& bk = back[static_cast<std::size_t>(k)];
        while (bk < b1 && runs[static_cast<std::size_t>(bk)].x1 + reach < A.x0) ++bk;
        for (int j = bk; j < b1 && runs[static_cast<std::size_t>(j)].x0 <= A.x1 + reach; ++j) ra = join(ra, j);
      }
    }
  }
  return n;
}

// Labels on a dense grid over the cells' bounding box (GridRuns); labels[i] is the component of
// cells[i]. Labels are numbered in the order the cells are given, as a flood fill seeded in that
// order would number them.
int label_cells(const std::vector<Cell>& cells, int reach, std::vector<int>& labels) {
  labels.assign(cells.size(), -1);
  if (cells.empty()) return 0;
  int xmin = INT_MAX, ymin = INT_MAX, xmax = INT_MIN, ymax = INT_MIN;
  for (const auto& c : cells) {
    xmin = std::min(xmin, c.first); xmax = std::max(xmax, c.first);
    ymin = std::min(ymin, c.second); ymax = std::max(ymax, c.second);
  }
  const int W = xmax - xmin + 1, H = ymax - ymin + 1;
  // Per grid position: -1 empty, -2 occupied, then the index of its run.
  static thread_local std::vector<int> at;  // scratch kept per thread between calls
  auto pos = [&](const Cell& c) { return static_cast<std::size_t>(c.second - ymin) * W + (c.first - xmin); };
  if (reach <= 0) {  // no neighbours: each distinct cell is its own component
    at.assign(static_cast<std::size_t>(W) * H, -1);
    for (const auto& c : cells) at[pos(c)] = -2;
    int next = 0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      int& a = at[pos(cells[i])];
      if (a == -2) a = next++;
      labels[i] = a;
    }
    return next;
  }
  static thread_local GridRuns gr;
  const std::size_t area = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  // Fewer cells than a sixteenth of the box, but at least one per 1024 of its cells (a height
  // band's surface cells over a room): the box as a bit grid, a word per 64 cells, and each
  // cell's run found among the runs of its row. Fewer still: runs from the cells sorted by
  // position, without any grid. The same runs and joins on every path.
  if (area > 16 * cells.size() && area <= 1024 * cells.size()) {
    static thread_local BitGrid bits;
    bits.reset(xmin, ymin, W, H);
    for (const auto& c : cells) bits.set(c.first, c.second);
    gr.label(bits, reach);
    static thread_local std::vector<int> first_label;
    first_label.assign(gr.runs.size(), -1);
    int next = 0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const int x = cells[i].first - xmin, y = cells[i].second - ymin;
      // the last run of row y starting at or before x holds it
      const auto first = gr.runs.begin() + gr.row_start[static_cast<std::size_t>(y)];
      const auto last = gr.runs.begin() + gr.row_start[static_cast<std::size_t>(y) + 1];
      const auto it = std::upper_bound(first, last, x, [](int v, const GridRuns::Run& R) { return v < R.x0; }) - 1;
      int& l = first_label[static_cast<std::size_t>(gr.find(static_cast<int>(it - gr.runs.begin())))];
      if (l < 0) l = next++;
      labels[i] = l;
    }
    return next;
  }
  if (area > 16 * cells.size()) {
    static thread_local std::vector<std::pair<std::int64_t, int>> sorted;
    static thread_local std::vector<int> run_of;
    sorted.resize(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i)
      sorted[i] = {static_cast<std::int64_t>(cells[i].second - ymin) * W + (cells[i].first - xmin), static_cast<int>(i)};
    std::sort(sorted.begin(), sorted.end());
    run_of.resize(cells.size());
    gr.label_sorted(sorted, W, H, run_of);
    gr.unite(H, reach);
    static thread_local std::vector<int> first_label;
    first_label.assign(gr.runs.size(), -1);
    int next = 0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      int& l = first_label[static_cast<std::size_t>(gr.find(run_of[i]))];
      if (l < 0) l = next++;
      labels[i] = l;
    }
    return next;
  }
  at.assign(static_cast<std::size_t>(W) * H, -1);
  for (const auto& c : cells) at[pos(c)] = -2;
  gr.label(at, W, H, reach);
  static thread_local std::vector<int> label_of;
  label_of.assign(gr.runs.size(), -1);
  int next = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int r = gr.find(at[pos(cells[i])]);
    int& l = label_of[static_cast<std::size_t>(r)];
    if (l < 0) l = next++;
    labels[i] = l;
  }
  return next;
}

// Andrew's monotone chain, written here rather than taken from Boost.Geometry: every
// component's footprint is a hull, and Boost's convex_hull (a copy into its own point and
// polygon types, sorted again) took about 2 us per component, 4 % of an extraction on office1.
// The footprint's points arrive sorted (compute_extent builds them column by column), so the
// sort is skipped when they are. Collinear points are dropped. A hull without area (one
// point, or points on one line) is given as Boost gave it, [a, b, a] with a and b its ends
// (a = b for one point): three vertices, a polygon that is a segment.
std::vector<std::pair<double, double>> convex_hull(std::vector<std::pair<double, double>> pts) {
  using Pt = std::pair<double, double>;
  if (!std::is_sorted(pts.begin(), pts.end())) std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  const std::size_t n = pts.size();
  if (n == 0) return pts;
  if (n < 3) return {pts.front(), pts.back(), pts.front()};
  // > 0 when o -> a -> b turns counter-clockwise
  auto turn = [](const Pt& o, const Pt& a, const Pt& b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  std::vector<Pt> h(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {  // lower hull, left to right
    while (k >= 2 && turn(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = n - 1, lower = k + 1; i-- > 0;) {  // upper hull, right to left
    while (k >= lower && turn(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);  // the last point is the first again
  if (h.size() < 3) return {pts.front(), pts.back(), pts.front()};  // all on one line
  return h;
}

}  // namespace domus::detail
