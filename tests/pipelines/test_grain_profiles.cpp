// Profiles binned by grain centre (pipelines/run/grain_profile_sampler.hpp) on
// synthetic samples whose means, standard errors and empty bins are known.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "pipelines/output/csv_table.hpp"
#include "pipelines/run/grain_profile_sampler.hpp"
#include "tests/support/gauss_samples.hpp"

namespace granfem::run {
namespace {

using test_support::Gauss;

TEST(GrainProfiles, KnownMeansStandardErrorsAndAnEmptyBin) {
  // Gap H = 3 m in 3 bins, U = 2 m/s. Bin 0: 4 grains a sample with
  // vx ~ N(0.6, 0.2), vy ~ N(0, 0.3), omega R ~ N(0.1, 0.05), independent;
  // bin 1: one grain at vx = 1 exactly; bin 2: never entered.
  const Real U = 2, sx = 0.2, sy = 0.3;
  const int samples = 2000, per = 4, blocks = 100;
  GrainProfileSampler p(3, 3.0, U, blocks);
  Gauss g(21);
  for (int s = 0; s < samples; ++s) {
    std::vector<GrainSample> grains;
    for (int k = 0; k < per; ++k) grains.push_back({0.5, 0.6 + sx * g(), sy * g(), 0.1 + 0.05 * g()});
    grains.push_back({1.5, 1.0, 0.0, 0.0});
    p.add_sample(grains, {0.5, 0.25, 0.0});
  }
  const output::CsvTable t = p.table();
  ASSERT_EQ(t.n_rows(), 3u);
  const Real N = samples * per;
  EXPECT_EQ(t.at(0, 1), N);
  EXPECT_EQ(t.at(1, 1), samples);
  EXPECT_EQ(t.at(2, 1), 0);
  // Bin 0, u/U = 0.3 with SE sx / sqrt(N) / U = 1.1e-3: the estimate lies
  // within 4 true SEs; the block SE (100 blocks of 20 samples) scatters by
  // 1 / sqrt(2 x 99) = 7 % about the truth: 25 % is 3.5 of those.
  const Real se_u = sx / std::sqrt(N) / U;
  EXPECT_NEAR(t.at(0, 2), 0.3, 4 * se_u);
  EXPECT_NEAR(t.at(0, 3) / se_u, 1.0, 0.25);
  // T/U^2 = 0.5 (sx^2 + sy^2) / U^2 = 0.01625; per grain the quantity
  // 0.5 ((vx - u)^2 + vy^2) / U^2 has variance (2 sx^4 + 2 sy^4) / 4 / U^4,
  // so SE = sqrt(that / N) = 1.95e-4: within 4 SEs, block SE within 25 %.
  const Real T = 0.5 * (sx * sx + sy * sy) / (U * U);
  const Real se_T = std::sqrt((2 * std::pow(sx, 4) + 2 * std::pow(sy, 4)) / 4 / std::pow(U, 4) / N);
  EXPECT_NEAR(t.at(0, 4), T, 4 * se_T);
  EXPECT_NEAR(t.at(0, 5) / se_T, 1.0, 0.25);
  // Spin omega R / U = 0.05, SE 0.05 / sqrt(N) / U.
  EXPECT_NEAR(t.at(0, 6), 0.05, 4 * 0.05 / std::sqrt(N) / U);
  // Bin 1: exact, no scatter.
  EXPECT_EQ(t.at(1, 2), 0.5);
  EXPECT_EQ(t.at(1, 3), 0.0);
  EXPECT_EQ(t.at(1, 4), 0.0);
  // Solid fraction per bin: the given constants, no scatter.
  EXPECT_EQ(t.at(0, 8), 0.5);
  EXPECT_EQ(t.at(1, 8), 0.25);
  EXPECT_EQ(t.at(0, 9), 0.0);
  // Independent samples: tau_int = 1/2; Sokal's estimate over n = 2000
  // samples with its window M ~ 3 scatters by sqrt(2 (2M + 1) / n) / 2 = 0.042:
  // 0.17 is 4 of those (a correlation time of one sample, tau = 1, is excluded).
  EXPECT_NEAR(t.at(0, 10), 0.5, 0.17);
  EXPECT_EQ(t.at(0, 11), blocks);
  EXPECT_EQ(t.at(0, 12), samples / blocks);
  // Bin 2, never entered: NaN (not u/U = 0), also after a CSV round trip.
  for (int c : {2, 3, 4, 5, 6, 7}) EXPECT_TRUE(std::isnan(t.at(2, c))) << "column " << c;
  const auto path = std::filesystem::temp_directory_path() / "granfem_grain_profiles_test.csv";
  t.write(path);
  const output::CsvTable back = output::read_csv(path);
  std::filesystem::remove(path);
  EXPECT_TRUE(std::isnan(back.at(2, 2)));
  EXPECT_EQ(back.at(0, 2), t.at(0, 2));
}

TEST(GrainProfiles, RecordsRoundTripForCheckpoints) {
  GrainProfileSampler a(2, 1.0, 1.0, 10), b(2, 1.0, 1.0, 10);
  for (int s = 0; s < 7; ++s) a.add_sample({{0.2, 0.1 * s, 0.0, 0.0}}, {});
  b.set_records(a.records());
  EXPECT_EQ(b.samples(), 7u);
  EXPECT_EQ(b.table().text(), a.table().text());
}

}  // namespace
}  // namespace granfem::run
