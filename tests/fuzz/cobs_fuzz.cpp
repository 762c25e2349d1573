// COBS (common/protocol, the firmware's and the host's) on any bytes. The first two bytes
// give a capacity; the rest is the data. Checked: encoding round-trips, holds no zero, stays
// within OBSCTL_COBS_MAX_ENCODED_BYTES and gives the same bytes in place (the layout the
// header allows); decoding never writes past the capacity (the buffers are exactly that
// big, so AddressSanitizer sees any overrun), gives the same bytes in place, and the
// incremental decoder accepts exactly what the one-shot decoder accepts, with the same
// bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "fuzz_check.hpp"
#include "protocol/obsctl_cobs.h"

namespace {

void encodeRoundTrip(const std::uint8_t* data, std::size_t len) {
  const std::size_t max = OBSCTL_COBS_MAX_ENCODED_BYTES(len);
  std::vector<std::uint8_t> enc(max);
  std::size_t encLen = 0;
  OBSCTL_FUZZ_CHECK(obsctl_cobs_encode(data, len, enc.data(), max, &encLen) == OBSCTL_COBS_OK, "encode fits the bound");
  OBSCTL_FUZZ_CHECK(encLen <= max && encLen >= 1, "encoded length");
  OBSCTL_FUZZ_CHECK(std::memchr(enc.data(), 0, encLen) == nullptr, "no zero in the encoding");

  // In place: the input at the end of the output area.
  std::vector<std::uint8_t> area(max);
  const std::size_t offset = len <= 254 ? 1 : max - len;
  if (len != 0) std::memcpy(area.data() + offset, data, len);
  std::size_t inPlaceLen = 0;
  OBSCTL_FUZZ_CHECK(obsctl_cobs_encode(area.data() + offset, len, area.data(), max, &inPlaceLen) == OBSCTL_COBS_OK,
                    "in-place encode");
  OBSCTL_FUZZ_CHECK(inPlaceLen == encLen && std::memcmp(area.data(), enc.data(), encLen) == 0, "in place = copied");

  std::vector<std::uint8_t> dec(len);
  std::size_t decLen = 0;
  OBSCTL_FUZZ_CHECK(obsctl_cobs_decode(enc.data(), encLen, dec.data(), len, &decLen) == OBSCTL_COBS_OK, "decodes");
  OBSCTL_FUZZ_CHECK(decLen == len && (len == 0 || std::memcmp(dec.data(), data, len) == 0), "round trip");

  // One byte less room than the data needs is an overflow, never a write past the end.
  if (len != 0) {
    std::vector<std::uint8_t> tight(len - 1);
    OBSCTL_FUZZ_CHECK(obsctl_cobs_decode(enc.data(), encLen, tight.data(), tight.size(), &decLen) ==
                          OBSCTL_COBS_ERR_OVERFLOW, "overflow reported");
  }
}

void decodeAny(const std::uint8_t* data, std::size_t len, std::size_t cap) {
  // Heap buffers of exactly `cap` bytes (at least one, so that the pointer is valid).
  std::unique_ptr<std::uint8_t[]> out(new std::uint8_t[cap == 0 ? 1 : cap]);
  std::size_t outLen = 0;
  const std::uint8_t rc = obsctl_cobs_decode(data, len, out.get(), cap, &outLen);
  if (rc == OBSCTL_COBS_OK) OBSCTL_FUZZ_CHECK(outLen <= cap && outLen <= len, "decoded length");

  std::vector<std::uint8_t> inPlace(data, data + len);
  std::size_t inPlaceLen = 0;
  const std::uint8_t rcInPlace =
      obsctl_cobs_decode(inPlace.data(), len, inPlace.data(), std::min(cap, len), &inPlaceLen);
  if (cap >= len) {
    OBSCTL_FUZZ_CHECK(rcInPlace == rc, "in place: same result");
    if (rc == OBSCTL_COBS_OK)
      OBSCTL_FUZZ_CHECK(inPlaceLen == outLen && std::memcmp(inPlace.data(), out.get(), outLen) == 0, "same bytes");
  }

  // The incremental decoder on the same bytes and a delimiter, when they hold no zero
  // (a zero is a delimiter to it, an error to the one-shot decoder).
  if (len == 0 || std::memchr(data, 0, len) != nullptr) return;
  std::unique_ptr<std::uint8_t[]> buf(new std::uint8_t[cap == 0 ? 1 : cap]);
  obsctl_cobs_decoder_t dec;
  obsctl_cobs_decoder_init(&dec, buf.get(), cap);
  for (std::size_t i = 0; i < len; ++i)
    OBSCTL_FUZZ_CHECK(obsctl_cobs_decoder_feed(&dec, data[i]) == OBSCTL_COBS_DEC_NONE, "no event before the delimiter");
  const std::uint8_t ev = obsctl_cobs_decoder_feed(&dec, 0);
  OBSCTL_FUZZ_CHECK((ev == OBSCTL_COBS_DEC_FRAME) == (rc == OBSCTL_COBS_OK), "incremental accepts what one-shot does");
  if (ev == OBSCTL_COBS_DEC_FRAME)
    OBSCTL_FUZZ_CHECK(dec.len == outLen && std::memcmp(buf.get(), out.get(), outLen) == 0, "incremental: same bytes");
  else if (rc == OBSCTL_COBS_ERR_OVERFLOW)
    OBSCTL_FUZZ_CHECK(ev == OBSCTL_COBS_DEC_OVERLONG, "overflow is overlong");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t cap = static_cast<std::size_t>(data[0] | (data[1] << 8)) % 1024u;
  encodeRoundTrip(data + 2, size - 2);
  decodeAny(data + 2, size - 2, cap);
  return 0;
}
