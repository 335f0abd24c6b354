// The superblock of an HDF5 file image (HDF5 File Format Specification 3.0, §II.A): versions 2
// and 3 end in a Jenkins lookup3 checksum (Jenkins 2006, "lookup3.c", hashlittle) of the bytes
// before it. HDF5 1.10.8's H5Fget_file_image clears the image's status flags (file open for
// writing) but keeps the checksum of the flagged superblock, so the image of a file open for
// writing is unreadable as it comes; mark_closed() clears the flags and recomputes the checksum.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fibredem::h5 {

// lookup3's hashlittle with initial value 0, as HDF5's H5_checksum_metadata.
inline uint32_t lookup3(const unsigned char* k, size_t length) {
  const auto rot = [](uint32_t x, int r) { return (x << r) | (x >> (32 - r)); };
  uint32_t a, b, c;
  a = b = c = 0xdeadbeef + static_cast<uint32_t>(length);
  const auto mix = [&] {
    a -= c;
    a ^= rot(c, 4);
    c += b;
    b -= a;
    b ^= rot(a, 6);
    a += c;
    c -= b;
    c ^= rot(b, 8);
    b += a;
    a -= c;
    a ^= rot(c, 16);
    c += b;
    b -= a;
    b ^= rot(a, 19);
    a += c;
    c -= b;
    c ^= rot(b, 4);
    b += a;
  };
  const auto word = [&](size_t at, size_t n) {  // up to 4 bytes, little endian
    uint32_t w = 0;
    for (size_t i = 0; i < n; ++i) w |= static_cast<uint32_t>(k[at + i]) << (8 * i);
    return w;
  };
  size_t at = 0;
  for (; length > 12; length -= 12, at += 12) {
    a += word(at, 4);
    b += word(at + 4, 4);
    c += word(at + 8, 4);
    mix();
  }
  if (length == 0) return c;
  a += word(at, std::min<size_t>(length, 4));
  if (length > 4) b += word(at + 4, std::min<size_t>(length - 4, 4));
  if (length > 8) c += word(at + 8, length - 8);
  c ^= b;
  c -= rot(b, 14);
  a ^= c;
  a -= rot(c, 11);
  b ^= a;
  b -= rot(a, 25);
  c ^= b;
  c -= rot(b, 16);
  a ^= c;
  a -= rot(c, 4);
  b ^= a;
  b -= rot(a, 14);
  c ^= b;
  c -= rot(b, 24);
  return c;
}

// Clears the status flags of a version 2 or 3 superblock at the start of `image` and rewrites
// its checksum; other versions (no flags, no checksum) are left as they are.
inline void mark_closed(std::vector<unsigned char>& image) {
  constexpr unsigned char signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (image.size() < 12 || !std::equal(signature, signature + 8, image.begin())) return;
  const unsigned version = image[8], offset_size = image[9];
  const size_t checksum_at = 12 + 4 * static_cast<size_t>(offset_size);  // 4 addresses follow
  if ((version != 2 && version != 3) || image.size() < checksum_at + 4) return;
  image[11] = 0;
  const uint32_t sum = lookup3(image.data(), checksum_at);
  for (int i = 0; i < 4; ++i) image[checksum_at + i] = static_cast<unsigned char>(sum >> (8 * i));
}

}  // namespace fibredem::h5
