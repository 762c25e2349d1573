// SAMPLE frames to trajectory rows with firmware.json's formats (link/sample_rows).
#include <gtest/gtest.h>

#include <cstring>

#include "link/sample_rows.hpp"
#include "obsctl_test_encoders.h"
#include "protocol/obsctl_protocol.h"

namespace obsctl::link {
namespace {

TEST(SampleRows, CountersAreExtendedAcrossWrapsAndWordsConvertedWithTheirFormats) {
  const obsctl_proto_dims_t dims{1, 1, 1};
  // A fixed-point x and xhat (30 fractional bits), a fixed u (29), a float32 y.
  SampleFormats formats{"test", std::string(64, '0'), {30, 30, 29, OBSCTL_PROTO_FORMAT_FLOAT32}};
  SampleRows rows(dims, 1000.0, formats);
  const std::uint16_t overruns[] = {65534, 65535, 1};
  for (int i = 0; i < 3; ++i) {
    const float third = 1.0f / 3.0f;
    std::uint32_t x = 0x20000000u, xh = 0xE0000000u, u = 0x08000000u, y = 0;
    std::memcpy(&y, &third, sizeof y);
    obsctl_proto_sample_t s{static_cast<std::uint32_t>(10 * i), &x, &xh, &u, &y, 1234, overruns[i], 0};
    std::uint8_t wire[OBSCTL_PROTO_MAX_WIRE_BYTES];
    std::size_t len = 0;
    ASSERT_EQ(obsctl_proto_encode_sample(static_cast<std::uint16_t>(65535 + i), &dims, &s, wire, sizeof wire, &len),
              OBSCTL_PROTO_OK);
    std::uint8_t buf[OBSCTL_PROTO_MAX_FRAME_BYTES];
    obsctl_proto_frame_t view{};
    ASSERT_EQ(obsctl_proto_decode_wire(wire, len, buf, sizeof buf, &view), OBSCTL_PROTO_OK);
    Frame f;
    f.type = view.type;
    f.seq = view.seq;
    f.payload.assign(view.payload, view.payload + view.payload_len);
    rows.add(f);
  }
  const auto& t = rows.trajectory().samples;
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].overruns, 65534u);
  EXPECT_EQ(t[2].overruns, 65537u);
  EXPECT_EQ(t[2].seq, 65537u);
  EXPECT_EQ(t[1].t, 0.01);
  EXPECT_EQ(t[1].x[0], 0.5);      // 2^29 / 2^30
  EXPECT_EQ(t[1].xhat[0], -0.5);  // -2^29 / 2^30
  EXPECT_EQ(t[1].u[0], 0.25);     // 2^27 / 2^29
  EXPECT_EQ(t[1].y[0], static_cast<double>(1.0f / 3.0f));
}

TEST(SampleRows, FormatsOfAnotherShapeAreRefused) {
  EXPECT_THROW(SampleRows({1, 1, 1}, 1000.0, SampleFormats{"test", "", {30, 30, 29}}), std::invalid_argument);
}

}  // namespace
}  // namespace obsctl::link
