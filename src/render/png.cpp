// SPDX-License-Identifier: MIT
// PNG through libpng, in memory (file writing stays with the caller: io's atomic writes).
#include <png.h>

#include <csetjmp>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "render/render.h"

namespace hexquant {
namespace {

void write_bytes(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
void flush_nothing(png_structp) {}

struct Reader {
  std::string_view bytes;
  std::size_t pos = 0;
};
void read_bytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<Reader*>(png_get_io_ptr(png));
  if (r->pos + n > r->bytes.size()) png_error(png, "truncated PNG");
  std::memcpy(out, r->bytes.data() + r->pos, n);
  r->pos += n;
}
// libpng reports through longjmp; its messages are not ours to print (stderr stays quiet).
void silent_warning(png_structp, png_const_charp) {}
void error_jump(png_structp png, png_const_charp) {
  png_longjmp(png, 1);
}

// The functions holding setjmp have only pointers and scalars in their frame, so libpng's
// longjmp (error_jump) skips no destructor; the C++ objects live in the callers.
bool write_png_rows(png_structp png, png_infop info, const Image* image, std::string* out,
                    png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, write_bytes, flush_nothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image->width),
               static_cast<png_uint_32>(image->height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 9);
  png_set_rows(png, info, rows);
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  return true;
}

bool read_png_header(png_structp png, png_infop info, Reader* reader, int* width, int* height) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, reader, read_bytes);
  png_set_user_limits(png, 1 << 15, 1 << 15);  // bounded allocation for hostile headers
  png_read_info(png, info);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_palette_to_rgb(png);
  png_set_expand_gray_1_2_4_to_8(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  *width = static_cast<int>(png_get_image_width(png, info));
  *height = static_cast<int>(png_get_image_height(png, info));
  return png_get_rowbytes(png, info) == 3 * static_cast<std::size_t>(*width);
}

bool read_png_rows(png_structp png, png_infop info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

std::string encode_png(const Image& image) {
  std::string out;
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>(&image.rgb[3 * static_cast<std::size_t>(y) * image.width]);
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, error_jump, silent_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  const bool ok = info && write_png_rows(png, info, &image, &out, rows.data());
  png_destroy_write_struct(&png, &info);
  if (!ok) throw std::bad_alloc();  // libpng fails on writing only when memory runs out
  return out;
}

Result<Image> decode_png(std::string_view bytes) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    return make_error(ErrorCode::MalformedInput, "not a PNG file (signature)");
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, error_jump, silent_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::bad_alloc();
  }
  Reader reader{bytes, 0};
  Image img;
  bool ok = read_png_header(png, info, &reader, &img.width, &img.height);
  if (ok) {
    img.rgb.resize(3 * static_cast<std::size_t>(img.width) * img.height);
    std::vector<png_bytep> rows(static_cast<std::size_t>(img.height));
    for (int y = 0; y < img.height; ++y)
      rows[y] = &img.rgb[3 * static_cast<std::size_t>(y) * img.width];
    ok = read_png_rows(png, info, rows.data());
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) return make_error(ErrorCode::MalformedInput, "corrupt PNG data");
  return img;
}

}  // namespace hexquant
