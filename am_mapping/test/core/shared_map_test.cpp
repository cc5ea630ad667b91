// SharedMap under concurrent readers and writers (also run under ThreadSanitizer by
// `make sanitize`): every reader sees a whole map — the boxes it has match its revision —
// never one half written, while writers insert, clear and replace.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "am_mapping/shared_map.h"

using namespace am_mapping;

namespace {

/// The map of "step" k: boxes 0..k-1 along x (0.2 m each, 0.4 m apart), rasterised at 0.1 m.
void addBoxes(OccupancyMap& m, int from, int to) {
  for (int i = from; i < to; ++i) {
    BoxObstacle b;
    b.min = Eigen::Vector3d(-2.0 + 0.4 * i, 0.0, 0.0);
    b.max = b.min + Eigen::Vector3d(0.2, 0.2, 0.2);
    m.addBox(b);
  }
}

int boxesSeen(const OccupancyMap& m) {
  int n = 0;
  for (int i = 0; i < 10; ++i) n += m.isOccupied(Eigen::Vector3d(-1.9 + 0.4 * i, 0.1, 0.1)) ? 1 : 0;
  return n;
}

}  // namespace

TEST(SharedMap, ReadersAlwaysSeeAWholeMapWhileWritersChangeIt) {
  SharedMap shared;
  EXPECT_FALSE(shared.read());
  EXPECT_FALSE(shared.modify([](OccupancyMap&) {}));
  shared.reset(std::make_unique<OccupancyMap>(Eigen::Vector3d(-2.5, -1, -1), Eigen::Vector3d(2.5, 1, 1), 0.1));
  std::atomic<bool> stop{false};
  std::atomic<long> reads{0}, torn{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 3; ++r)
    readers.emplace_back([&] {
      while (!stop) {
        const SharedMap::ReadHandle map = shared.read();
        // Boxes are only ever added in order and removed all at once: a whole map holds a
        // prefix 0..k-1; a torn one would show a gap.
        bool gap = false;
        for (int i = 0; i < 10; ++i) {
          const bool occ = map->isOccupied(Eigen::Vector3d(-1.9 + 0.4 * i, 0.1, 0.1));
          if (occ && gap) ++torn;
          if (!occ) gap = true;
        }
        ++reads;
      }
    });
  std::thread writer([&] {
    for (int round = 0; round < 30; ++round) {
      for (int k = 0; k < 10; ++k) shared.modify([k](OccupancyMap& m) { addBoxes(m, k, k + 1); });
      if (round % 3 == 2) {  // replace the whole map
        shared.reset(std::make_unique<OccupancyMap>(Eigen::Vector3d(-2.5, -1, -1), Eigen::Vector3d(2.5, 1, 1), 0.1));
      } else {  // cleared in place
        shared.modify([](OccupancyMap& m) { m.clear(); });
      }
    }
    shared.modify([](OccupancyMap& m) { addBoxes(m, 0, 10); });
    stop = true;
  });
  writer.join();
  for (auto& t : readers) t.join();
  EXPECT_GT(reads.load(), 0);
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(boxesSeen(*shared.read()), 10);
}
