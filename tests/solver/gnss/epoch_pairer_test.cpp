// EpochPairer on in-memory streams with gaps on either side and tag jitter.
#include "dualheading/solver/gnss/epoch_pairer.h"

#include <gtest/gtest.h>

#include <vector>

namespace dualheading::solver {
namespace {

class VectorSource : public io::ObsSource {
 public:
  explicit VectorSource(std::vector<double> tows) : tows_(std::move(tows)) {}
  bool Next(io::ObsEpoch* epoch) override {
    if (i_ >= tows_.size()) return false;
    epoch->time = io::GnssTime::FromWeekTow(2320, tows_[i_++]);
    return true;
  }
  const std::string& name() const override { return name_; }

 private:
  std::vector<double> tows_;
  std::size_t i_ = 0;
  std::string name_ = "vector";
};

TEST(EpochPairer, PairsByTagAndCountsGaps) {
  VectorSource base({100, 101, 102, 103, 105});
  VectorSource rover({99, 100.0008, 102, 103.5, 104, 105});
  EpochPairer pairer(base, rover);
  io::ObsEpoch b;
  std::optional<io::ObsEpoch> r;
  std::vector<bool> paired;
  while (pairer.Next(&b, &r)) {
    paired.push_back(r.has_value());
    if (r) {
      EXPECT_LT(std::abs(r->time - b.time), 0.001);
    }
  }
  EXPECT_EQ(paired, (std::vector<bool>{true, false, true, false, true}));
  EXPECT_EQ(pairer.counts().base_epochs, 5);
  EXPECT_EQ(pairer.counts().paired, 3);
  EXPECT_EQ(pairer.counts().base_only, 2);
  EXPECT_EQ(pairer.counts().rover_only, 3);  // 99, 103.5, 104
}

TEST(EpochPairer, RoverEndsEarly) {
  VectorSource base({1, 2, 3});
  VectorSource rover({1});
  EpochPairer pairer(base, rover);
  io::ObsEpoch b;
  std::optional<io::ObsEpoch> r;
  int n = 0, with = 0;
  while (pairer.Next(&b, &r)) {
    ++n;
    with += r.has_value();
  }
  EXPECT_EQ(n, 3);
  EXPECT_EQ(with, 1);
}

}  // namespace
}  // namespace dualheading::solver
