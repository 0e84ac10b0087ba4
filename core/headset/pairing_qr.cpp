#include "core/headset/pairing_qr.hpp"

#include <opencv2/objdetect.hpp>

#include "core/common/error.hpp"

namespace hg::headset {

namespace {

/// Bytes a version-40 symbol holds in byte mode at level M (ISO/IEC 18004, table 7). OpenCV
/// 4.6's encoder does not return for longer texts, so they are refused before it sees them.
constexpr std::size_t kMaxBytesLevelM = 2331;

}  // namespace

QrBitmap encodeQr(const std::string& text) {
  if (text.empty()) throw LoadError("", 0, "qr", "nothing to encode");
  if (text.size() > kMaxBytesLevelM)
    throw LoadError("", 0, "qr",
                    "cannot encode " + std::to_string(text.size()) +
                        " bytes: a QR code at level M holds at most " +
                        std::to_string(kMaxBytesLevelM));
  cv::QRCodeEncoder::Params params;
  params.correction_level = cv::QRCodeEncoder::CORRECT_LEVEL_M;
  params.mode = cv::QRCodeEncoder::MODE_BYTE;
  cv::Mat image;
  try {
    cv::QRCodeEncoder::create(params)->encode(text, image);
  } catch (const cv::Exception& e) {
    throw LoadError("", 0, "qr",
                    "cannot encode " + std::to_string(text.size()) + " bytes: " + e.err);
  }
  if (image.empty() || image.rows != image.cols || image.type() != CV_8UC1)
    throw LoadError("", 0, "qr",
                    "cannot encode " + std::to_string(text.size()) + " bytes (too long?)");
  // OpenCV draws the symbol with a light border (its quiet zone): find the dark extent.
  int first = image.rows, last = -1;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      if (image.at<std::uint8_t>(r, c) < 128) {
        first = std::min({first, r, c});
        last = std::max({last, r, c});
      }
  if (last < first) throw LoadError("", 0, "qr", "the encoder drew no symbol");
  QrBitmap bitmap;
  bitmap.size = last - first + 1;
  bitmap.modules.resize(static_cast<std::size_t>(bitmap.size) * bitmap.size);
  for (int r = 0; r < bitmap.size; ++r)
    for (int c = 0; c < bitmap.size; ++c)
      bitmap.modules[r * bitmap.size + c] =
          image.at<std::uint8_t>(first + r, first + c) < 128 ? 1 : 0;
  return bitmap;
}

std::string pairingUrl(const std::string& page_url, const std::string& token) {
  return page_url + "#token=" + token;
}

}  // namespace hg::headset
