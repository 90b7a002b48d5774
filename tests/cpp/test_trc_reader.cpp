#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/trc.hpp"

using namespace mocaplabel;

namespace {

const std::string kHeader =
    "PathFileType\t4\t(X/Y/Z)\tt.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
    "60.00\t60.00\t2\t2\tmm\t60.00\t23\t2\n"
    "Frame#\tTime\tA\t\t\tB\t\t\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n";

io::Capture read(const std::string& text) { return io::read_trc_bytes(text.data(), text.size(), "t.trc"); }

}  // namespace

TEST(TrcReader, EmptyFieldsAreMissingAndFramesStartAnywhere) {
  auto c = read(kHeader + "23\t  0.000\t1\t2\t3\t\t\t\n24\t0.0167\t4\t5\t6\t7\t8\t9\t\n");
  ASSERT_EQ(c.frames, 2);
  EXPECT_EQ(c.first_frame, 23);
  EXPECT_EQ(c.labels, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(c.up_axis, 'Y');
  EXPECT_FLOAT_EQ(c.xyz[0], 0.001f);
  EXPECT_TRUE(std::isnan(c.xyz[3]) && std::isnan(c.xyz[5]));
  EXPECT_FLOAT_EQ(c.xyz[11], 0.009f);
}

TEST(TrcReader, AllZeroCoordinatesAreMissing) {
  auto c = read(kHeader + "23\t0\t0\t0\t0\t0\t0\t1\n24\t0.1\t1\t2\t3\t4\t5\t6\n");
  EXPECT_TRUE(std::isnan(c.xyz[0]));
  EXPECT_FLOAT_EQ(c.xyz[5], 0.001f);  // one zero coordinate is a coordinate
}

TEST(TrcReader, SpacesInsideAFieldDoNotSplitIt) {
  // Splitting on white space would shift B's fields into A's.
  auto c = read(kHeader + "23\t 0.0\t\t\t\t7\t8\t9\n24\t0.1\t1\t2\t3\t4\t5\t6\n");
  EXPECT_TRUE(std::isnan(c.xyz[0]));
  EXPECT_FLOAT_EQ(c.xyz[3], 0.007f);
}

TEST(TrcReader, FewerRowsThanDeclaredIsTruncated) {
  EXPECT_THROW(read(kHeader + "23\t0\t1\t2\t3\t4\t5\t6\n"), FileFormatError);
  EXPECT_THROW(read(kHeader.substr(0, 60)), FileFormatError);
  EXPECT_THROW(read("hello\n1\n2\n3\n4\n"), FileFormatError);
}

TEST(TrcReader, WriterTextReadsBackExactly) {
  io::Capture c;
  c.frames = 2;
  c.columns = 2;
  c.rate = 120;
  c.first_frame = 5;
  c.labels = {"A", "B"};
  c.xyz = {0.1234567f, -1.5f, 2.0e-4f, NAN, NAN, NAN, 1.0f / 3.0f, 2.0f / 3.0f, -0.7777777f, 0.5f, 0.25f, 0.125f};
  auto text = io::trc_text(c, "x.trc");
  auto back = io::read_trc_bytes(text.data(), text.size(), "x.trc");
  ASSERT_EQ(back.xyz.size(), c.xyz.size());
  for (std::size_t k = 0; k < c.xyz.size(); ++k) {
    if (std::isnan(c.xyz[k])) EXPECT_TRUE(std::isnan(back.xyz[k]));
    else EXPECT_EQ(back.xyz[k], c.xyz[k]) << k;
  }
  EXPECT_EQ(back.first_frame, 5);
}
