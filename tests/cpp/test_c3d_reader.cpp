#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>

#include "c3d_test_builder.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/io/c3d.hpp"

using namespace mocaplabel;
using c3d_test::Builder;
using io::C3dProcessor;

namespace {

// Two points, three frames; point 1 is missing in frame 1 (negative residual word).
std::vector<float> sample_points(bool floats) {
  std::vector<float> v;
  for (int f = 0; f < 3; ++f) {
    v.insert(v.end(), {100.0f + f, 200.0f, 300.0f, floats ? 2.0f : 2.0f});
    if (f == 1) v.insert(v.end(), {0.0f, 0.0f, 0.0f, -1.0f});
    else v.insert(v.end(), {-50.0f, 25.0f + f, 1000.0f, 3.0f});
  }
  return v;
}

// `more` adds parameters of its own.
std::vector<std::uint8_t> sample_file(C3dProcessor p, bool floats, int analog_channels = 0,
                                      const std::function<void(Builder&)>& more = {}) {
  Builder b(p, floats);
  b.group(1, "POINT");
  b.group(2, "ANALOG");
  b.param_i16(1, "USED", {2});
  b.param_f32(1, "SCALE", floats ? -0.5f : 0.5f);
  b.param_f32(1, "RATE", 100.0f);
  b.param_strings(1, "LABELS", {"LASI", "RASI"}, 4);
  b.param_strings(1, "UNITS", {"mm"}, 2);
  b.param_i16(2, "USED", {analog_channels});
  b.param_f32(2, "RATE", 400.0f);  // 4 analog samples per point frame
  if (more) more(b);
  // Integer files store coordinates / scale.
  std::vector<float> pts = sample_points(floats);
  if (!floats)
    for (std::size_t k = 0; k < pts.size(); ++k)
      if (k % 4 != 3) pts[k] /= 0.5f;
  // The header's analog word is deliberately wrong: the ANALOG parameters rule.
  return b.build(2, 3, floats ? -0.5f : 0.5f, 100.0f, pts, analog_channels * 4);
}

void expect_sample(const io::Capture& c) {
  ASSERT_EQ(c.frames, 3);
  ASSERT_EQ(c.columns, 2);
  EXPECT_EQ(c.labels, (std::vector<std::string>{"LASI", "RASI"}));
  EXPECT_EQ(c.rate, 100.0);
  for (int f = 0; f < 3; ++f) {
    EXPECT_FLOAT_EQ(c.xyz[static_cast<std::size_t>(f * 6 + 0)], (100.0f + f) * 0.001f);
    EXPECT_FLOAT_EQ(c.xyz[static_cast<std::size_t>(f * 6 + 2)], 0.3f);
    EXPECT_FLOAT_EQ(c.residuals[static_cast<std::size_t>(f * 2)], 2.0f * 0.5f * 0.001f);  // byte x scale, mm to metres
  }
  EXPECT_TRUE(std::isnan(c.xyz[9]));  // frame 1, point 1
  EXPECT_LT(c.residuals[3], 0.0f);
  EXPECT_FLOAT_EQ(c.xyz[15], -0.05f);
  EXPECT_FLOAT_EQ(c.xyz[16], 0.027f);
}

}  // namespace

TEST(C3dReader, DecFloatConversionIsExact) {
  for (float v : {1.0f, -2.5f, 0.1f, 1234.5678f, -1e-3f, 3.0e6f}) {
    std::uint8_t b[4];
    io::float_to_dec(v, b);
    EXPECT_EQ(io::dec_to_float(b), v);
  }
  // 1.0 in VAX F: exponent 129, zero fraction: word 0x4080, stored low byte first.
  const std::uint8_t one[4] = {0x80, 0x40, 0x00, 0x00};
  EXPECT_EQ(io::dec_to_float(one), 1.0f);
  const std::uint8_t zero[4] = {0, 0, 0, 0};
  EXPECT_EQ(io::dec_to_float(zero), 0.0f);
}

std::string processor_name(const ::testing::TestParamInfo<std::tuple<C3dProcessor, bool>>& info) {
  static const char* names[] = {"Intel", "Dec", "Mips"};
  return std::string(names[static_cast<int>(std::get<0>(info.param)) - 84]) +
         (std::get<1>(info.param) ? "Float" : "Integer");
}

class AllProcessors : public ::testing::TestWithParam<std::tuple<C3dProcessor, bool>> {};

TEST_P(AllProcessors, ReadsTheSameCapture) {
  auto [p, floats] = GetParam();
  auto bytes = sample_file(p, floats);
  expect_sample(io::read_c3d_bytes(bytes.data(), bytes.size(), "hand.c3d"));
}

TEST_P(AllProcessors, SkipsAnalogSizedByParameters) {
  auto [p, floats] = GetParam();
  auto bytes = sample_file(p, floats, 3);
  expect_sample(io::read_c3d_bytes(bytes.data(), bytes.size(), "analog.c3d"));
}

// A parameter no writer owns comes back after read -> write -> read with its
// values, case and description, whatever byte order the source used; one the
// writer derives (POINT:RATE) does not come along.
TEST_P(AllProcessors, CarriesParametersItDoesNotOwn) {
  auto [p, floats] = GetParam();
  const auto source = sample_file(p, floats, 0, [](Builder& b) {
    b.group(3, "Subjects");
    b.param_strings(1, "ANGLES", {"RASI"}, 4);  // names a point
    b.param_i16(3, "Used", {1});
    b.param_f32(3, "Height", 1.75f);
    b.param_strings(3, "NAMES", {"Jo"}, 2);
  });
  const io::Capture read = io::read_c3d_bytes(source.data(), source.size(), "carry.c3d");
  ASSERT_EQ(read.c3d_parameters.size(), 4u);  // ANGLES and the three of "Subjects"
  EXPECT_TRUE(read.c3d_parameters[0].names_points);
  const auto bytes = io::c3d_bytes(read);
  const io::Capture back = io::read_c3d_bytes(bytes.data(), bytes.size(), "written.c3d");
  // Beside them the written file holds what the writer adds (its MANUFACTURER, TRIAL:CAMERA_RATE).
  auto find = [](const io::Capture& c, const std::string& group, const std::string& name) {
    for (const auto& q : c.c3d_parameters)
      if (q.group == group && q.name == name) return &q;
    return static_cast<const io::C3dCarriedParameter*>(nullptr);
  };
  for (const auto& a : read.c3d_parameters) {
    const auto* c = find(back, a.group, a.name);
    ASSERT_NE(c, nullptr) << a.group << ":" << a.name;
    EXPECT_EQ(c->dims, a.dims);
    EXPECT_EQ(c->data, a.data) << c->name;
  }
  float height;
  std::memcpy(&height, find(back, "Subjects", "Height")->data.data(), 4);
  EXPECT_EQ(height, 1.75f);  // Intel bytes, from any source
  // A point list keeps only the points written: without RASI, ANGLES goes.
  io::Capture one = back;
  one.columns = 1;
  one.labels = {"LASI"};
  one.xyz.resize(static_cast<std::size_t>(one.frames) * 3);
  one.residuals.clear();
  one.descriptions.clear();
  const auto fewer = io::c3d_bytes(one);
  EXPECT_EQ(find(io::read_c3d_bytes(fewer.data(), fewer.size(), "one.c3d"), "POINT", "ANGLES"), nullptr);
  EXPECT_NE(find(back, "POINT", "ANGLES"), nullptr);
}

// What py-c3d and the C3D manual check: the header's analog samples per frame
// is ANALOG:RATE / POINT:RATE and its analog words ANALOG:USED times that; the
// confidence in its analog channels reads back.
TEST(C3dWriter, HeaderAgreesWithTheAnalogParametersAndConfidenceReadsBack) {
  io::Capture c;
  c.frames = 2;
  c.columns = 2;
  c.rate = 120;
  c.labels = {"A", "B"};
  c.xyz = {0.1f, 0.2f, 0.3f, NAN, NAN, NAN, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f};
  for (bool with_confidence : {false, true}) {
    c.confidence = with_confidence ? std::vector<float>{0.9f, 0.0f, 0.5f, 1.0f} : std::vector<float>{};
    const auto bytes = io::c3d_bytes(c);
    const auto word = [&](int n) { return bytes[static_cast<std::size_t>(2 * (n - 1))] | bytes[2 * n - 1] << 8; };
    EXPECT_EQ(word(10), 1);  // ANALOG:RATE is the point rate
    EXPECT_EQ(word(3), with_confidence ? 2 : 0);
    const auto back = io::read_c3d_bytes(bytes.data(), bytes.size(), "conf.c3d");
    EXPECT_EQ(back.confidence, c.confidence);
    EXPECT_EQ(back.xyz[6], 0.4f);
  }
}

INSTANTIATE_TEST_SUITE_P(C3dReader, AllProcessors,
                         ::testing::Combine(::testing::Values(C3dProcessor::Intel, C3dProcessor::Dec,
                                                              C3dProcessor::Mips),
                                            ::testing::Bool()),
                         processor_name);

TEST(C3dReader, TruncationAnywhereIsAFileFormatError) {
  auto bytes = sample_file(C3dProcessor::Mips, true);
  const std::size_t data_end = 1024 + 3 * 2 * 16;
  for (std::size_t cut = 0; cut < data_end; cut += 7) {
    try {
      io::read_c3d_bytes(bytes.data(), cut, "cut.c3d");
      ADD_FAILURE() << "no error at cut " << cut;
    } catch (const FileFormatError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.c3d"), std::string::npos);
    }
  }
}

TEST(C3dReader, UnknownProcessorAndKeyAreErrors) {
  auto bytes = sample_file(C3dProcessor::Intel, true);
  bytes[512 + 3] = 90;
  EXPECT_THROW(io::read_c3d_bytes(bytes.data(), bytes.size(), "p.c3d"), FileFormatError);
  bytes = sample_file(C3dProcessor::Intel, true);
  bytes[1] = 0;
  EXPECT_THROW(io::read_c3d_bytes(bytes.data(), bytes.size(), "k.c3d"), FileFormatError);
}

TEST(C3dReader, HugeDeclaredFramesDoNotAllocate) {
  Builder b(C3dProcessor::Intel, true);
  b.group(1, "POINT");
  b.param_i16(1, "USED", {2});
  b.param_f32(1, "FRAMES", 3.0e9f);
  auto bytes = b.build(2, 3, -1.0f, 100.0f, std::vector<float>(24, 1.0f));
  EXPECT_THROW(io::read_c3d_bytes(bytes.data(), bytes.size(), "big.c3d"), FileFormatError);
}

TEST(C3dWriter, WriterOutputReadsBack) {
  io::Capture c;
  c.frames = 2;
  c.columns = 1;
  c.rate = 50;
  c.labels = {"A"};
  c.units = "m";
  c.xyz = {0.1f, 0.2f, 0.3f, NAN, NAN, NAN};
  auto bytes = io::c3d_bytes(c);
  EXPECT_EQ(bytes.size() % 512, 0u);
  auto back = io::read_c3d_bytes(bytes.data(), bytes.size(), "w.c3d");
  EXPECT_EQ(back.xyz[0], 0.1f);
  EXPECT_TRUE(std::isnan(back.xyz[3]));
  EXPECT_EQ(back.labels, c.labels);
}

TEST(C3dReader, SharedSamplesAgreeAcrossProcessors) {
  const std::string dir = std::string(MOCAPLABEL_SHARED_DATA) + "/c3d_samples/";
  if (!std::ifstream(dir + "sample01_Eb015pi.c3d")) GTEST_SKIP() << "no shared data";
  auto ref = io::read_c3d(dir + "sample01_Eb015pi.c3d");
  for (const char* name : {"sample01_Eb015pr.c3d", "sample01_Eb015si.c3d", "sample01_Eb015vr.c3d"}) {
    auto c = io::read_c3d(dir + name);
    ASSERT_EQ(c.xyz.size(), ref.xyz.size()) << name;
    for (std::size_t k = 0; k < c.xyz.size(); ++k) {
      ASSERT_EQ(std::isnan(c.xyz[k]), std::isnan(ref.xyz[k])) << name << " " << k;
      if (!std::isnan(c.xyz[k])) ASSERT_NEAR(c.xyz[k], ref.xyz[k], 1e-6) << name;
    }
  }
}
