#include "microsteer/core/ImageToLab.h"

#include <gtest/gtest.h>

namespace microsteer {
namespace {

TEST(ImageToLab, BottomLeftPixelCentreIsTheLabOrigin) {
    const ImageToLab conv(0.5, 100);
    const LabVec_um p = conv.toLab(PixelVec{0.0, 99.0});
    EXPECT_DOUBLE_EQ(p.x, 0.0);
    EXPECT_DOUBLE_EQ(p.y, 0.0);
}

TEST(ImageToLab, RowsGoDownWhileLabYGoesUp) {
    const ImageToLab conv(0.345, 1024);
    const LabVec_um top = conv.toLab(PixelVec{10.0, 0.0});
    const LabVec_um lower = conv.toLab(PixelVec{10.0, 10.0});
    EXPECT_GT(top.y, lower.y);
    EXPECT_NEAR(top.y - lower.y, 3.45, 1e-12);
}

TEST(ImageToLab, RoundTripsPositionsAndDisplacements) {
    const ImageToLab conv(0.345, 1024);
    const PixelVec p{123.25, 456.5};
    const PixelVec back = conv.toPixels(conv.toLab(p));
    EXPECT_NEAR(back.x, p.x, 1e-9);
    EXPECT_NEAR(back.y, p.y, 1e-9);
    const PixelVec d{3.0, -4.0};
    const LabVec_um d_um = conv.displacementToLab(d);
    EXPECT_NEAR(d_um.x, 3.0 * 0.345, 1e-12);
    EXPECT_NEAR(d_um.y, 4.0 * 0.345, 1e-12);
    const PixelVec d_back = conv.displacementToPixels(d_um);
    EXPECT_NEAR(d_back.x, d.x, 1e-12);
    EXPECT_NEAR(d_back.y, d.y, 1e-12);
}

TEST(ImageToLab, ImageMicronsAreScaledPixelsWithYDown) {
    const ImageToLab conv(0.5, 200);
    const LabVec_um lab = conv.toLab(ImageMicrons{10.0, 20.0});  // pixel (20, 40)
    const PixelVec px = conv.toPixels(lab);
    EXPECT_NEAR(px.x, 20.0, 1e-12);
    EXPECT_NEAR(px.y, 40.0, 1e-12);
    const ImageMicrons im = conv.toImageMicrons(lab);
    EXPECT_NEAR(im.x_um, 10.0, 1e-12);
    EXPECT_NEAR(im.y_um, 20.0, 1e-12);
}

}  // namespace
}  // namespace microsteer
