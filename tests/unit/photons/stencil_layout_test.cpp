// stencilLayout() (worker/photons/stencil_slots.cpp): blocks of side x side pixels
// laid out over rows within the largest framebuffer, or a SettingsError.
#include <gtest/gtest.h>

#include "common/error.h"
#include "photons/stencil_slots.h"

namespace pf {
namespace {

TEST(StencilLayout, NearlySquareAndCoversEveryCell) {
    for (uint32_t cells : {1u, 2u, 120u, 121u, 4097u, 65536u}) {
        const StencilLayout l = stencilLayout(cells, 4, 16384);
        EXPECT_EQ(l.slots, 16u);
        EXPECT_GE(uint64_t(l.blocksPerRow) * l.rows, cells);
        EXPECT_LT(uint64_t(l.blocksPerRow) * (l.rows - 1), cells);  // no empty row
        EXPECT_LE(l.rows, l.blocksPerRow + 1);
        EXPECT_EQ(l.width, int(l.blocksPerRow * 4));
        EXPECT_EQ(l.height, int(l.rows * 4));
    }
}

TEST(StencilLayout, FillsTheLargestFramebufferAndNoMore) {
    // 30 pixels hold 10 x 10 blocks of 3 x 3.
    const StencilLayout l = stencilLayout(100, 3, 30);
    EXPECT_EQ(l.blocksPerRow, 10u);
    EXPECT_EQ(l.rows, 10u);
    EXPECT_EQ(l.width, 30);
    EXPECT_EQ(l.height, 30);
    EXPECT_THROW(stencilLayout(101, 3, 30), SettingsError);
    EXPECT_THROW(stencilLayout(1, 3, 2), SettingsError);
}

TEST(StencilLayout, RefusesMoreSlotsThanItsLimit) {
    const uint32_t cells = uint32_t(kMaxStencilSlots / 16) + 1;
    EXPECT_THROW(stencilLayout(cells, 4, 1 << 20), SettingsError);
    EXPECT_NO_THROW(stencilLayout(uint32_t(kMaxStencilSlots / 16), 4, 1 << 20));
}

}  // namespace
}  // namespace pf
