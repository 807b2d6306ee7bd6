#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "render/photon_budget.h"

namespace pf {
namespace {

RenderSettings sized(int width, int height) {
    RenderSettings s;
    s.width = width;
    s.height = height;
    return s;
}

}  // namespace

TEST(PhotonBudget, AutoIsTheDefault) {
    const RenderSettings s;
    EXPECT_EQ(s.photons, RenderSettings::kAutoPhotons);
    EXPECT_EQ(s.causticPhotons, RenderSettings::kAutoPhotons);
    EXPECT_TRUE(PhotonBudget(s, true).automatic());
    EXPECT_EQ(s.toJson()["photons"], "auto");
    EXPECT_EQ(RenderSettings::fromJson({{"photons", "auto"}}).photons, RenderSettings::kAutoPhotons);
    EXPECT_EQ(RenderSettings::fromJson({{"photons", 1234}}).photons, 1234);
}

TEST(PhotonBudget, RefusesWhatIsNeitherACountNorAuto) {
    EXPECT_THROW(RenderSettings::fromJson({{"photons", "many"}}), SettingsError);
    EXPECT_THROW(RenderSettings::fromJson({{"photons", -1}}), SettingsError);  // not a back door to auto
    EXPECT_THROW(RenderSettings::fromJson({{"causticPhotons", "Auto"}}), SettingsError);
    EXPECT_THROW(RenderSettings::fromJson({{"photons", 1 << 27}}), SettingsError);
}

TEST(PhotonBudget, ExplicitCountsAreTracedEveryPass) {
    RenderSettings s = sized(256, 256);
    s.photons = 30000;
    s.causticPhotons = 7000;
    const PhotonBudget b(s, true);
    EXPECT_FALSE(b.automatic());
    for (uint32_t pass : {0u, 1u, 63u, 100000u}) {
        EXPECT_EQ(b.forPass(pass).photons, 30000u);
        EXPECT_EQ(b.forPass(pass).causticPhotons, 7000u);
    }
    EXPECT_EQ(PhotonBudget(s, false).forPass(3).causticPhotons, 0u);  // no caustic map, none aimed
}

TEST(PhotonBudget, AutoStartsAtAQuarterOfThePixelsAndGrowsAsTheSquareRootOfThePass) {
    const PhotonBudget b(sized(256, 256), true);
    EXPECT_EQ(b.forPass(0).photons, 16384u);
    EXPECT_EQ(b.forPass(3).photons, 32768u);    // sqrt(4) = 2
    EXPECT_EQ(b.forPass(15).photons, 65536u);   // sqrt(16) = 4
    EXPECT_EQ(b.forPass(63).photons, 131072u);  // sqrt(64) = 8, the ceiling is 2 * 65536
    EXPECT_EQ(b.forPass(1000).photons, 131072u);
    for (uint32_t pass = 1; pass < 200; ++pass) {
        EXPECT_GE(b.forPass(pass).photons, b.forPass(pass - 1).photons) << pass;
        EXPECT_EQ(b.forPass(pass).photons % 256u, 0u) << pass;
        EXPECT_EQ(b.forPass(pass).causticPhotons, std::max(100000u, b.forPass(pass).photons / 2)) << pass;
    }
    EXPECT_EQ(b.most(64).photons, b.forPass(63).photons);
}

TEST(PhotonBudget, AutoScalesWithTheImageWithinItsBounds) {
    // A thumbnail still gets a map that says something about its lights.
    EXPECT_EQ(PhotonBudget(sized(32, 24), true).forPass(0).photons, 4096u);
    EXPECT_GE(PhotonBudget(sized(32, 24), true).forPass(999).photons, 4096u);
    // 1920x1080 starts at a quarter of its pixels, to the 256-photon granule.
    const uint32_t first = PhotonBudget(sized(1920, 1080), true).forPass(0).photons;
    EXPECT_NEAR(double(first), 1920.0 * 1080 / 4, 256.0);
    // A 16384^2 frame stops at the most a pass emits, 2^22.
    EXPECT_EQ(PhotonBudget(sized(16384, 16384), true).forPass(10000).photons, 1u << 22);
}

// A server holds "auto" to RenderSettings::mostPhotonsPerPass(): no pass may emit more.
TEST(PhotonBudget, NoPassExceedsWhatServersAreTold) {
    for (auto [w, h] : {std::pair{1, 1}, {32, 24}, {45, 45}, {256, 256}, {333, 207}, {1920, 1080}, {4096, 4096},
                        {16384, 16384}}) {
        const RenderSettings s = sized(w, h);
        const PhotonBudget b(s, true);
        EXPECT_LE(int(b.forPass(1u << 20).photons), s.mostPhotonsPerPass()) << w << "x" << h;
        EXPECT_GE(int(b.forPass(1u << 20).photons), s.mostPhotonsPerPass() - 255) << w << "x" << h;
    }
    RenderSettings fixed;
    fixed.photons = 77;
    EXPECT_EQ(fixed.mostPhotonsPerPass(), 77);
}

TEST(PhotonBudget, CausticPhotonsFollowOnlyWhereTheyHaveAMap) {
    RenderSettings s = sized(128, 128);
    s.photons = 300000;  // explicit photons, causticPhotons still auto: half of them
    EXPECT_EQ(PhotonBudget(s, true).forPass(5).causticPhotons, 150000u);
    s.photons = 10000;  // but never fewer than 100000 (photon_budget.h says why)
    EXPECT_EQ(PhotonBudget(s, true).forPass(5).causticPhotons, 100000u);
    EXPECT_EQ(PhotonBudget(s, false).forPass(5).causticPhotons, 0u);
    s.causticPhotons = 0;  // caustics from the regular photons
    EXPECT_EQ(PhotonBudget(s, true).forPass(5).causticPhotons, 0u);
}

TEST(PhotonBudget, UnseenCausticsGetAProbe) {
    RenderSettings s = sized(256, 256);
    const PhotonBudget b(s, true);
    EXPECT_EQ(b.forPass(7, false).photons, b.forPass(7).photons);  // the global map is not touched
    EXPECT_EQ(b.forPass(7, false).causticPhotons * 16, b.forPass(7).causticPhotons);
    s.causticPhotons = 5000;  // an explicit count is traced whatever is seen
    EXPECT_EQ(PhotonBudget(s, true).forPass(7, false).causticPhotons, 5000u);
}

TEST(PhotonBudget, DescribesItselfForThePlan) {
    EXPECT_NE(PhotonBudget(sized(256, 256), true).describe().find("16384 in the first pass"), std::string::npos);
    RenderSettings s = sized(64, 64);
    s.photons = 500;
    s.causticPhotons = 0;
    EXPECT_EQ(PhotonBudget(s, true).describe(), "500 photons a pass; caustic photons from the regular ones");
}

}  // namespace pf
