// The pairing QR code: what the encoder draws decodes back to the pairing URL with an
// independent decoder (ZBar; Debian's OpenCV is built without its QR decoder, quirc), and the
// symbol has the structure ISO/IEC 18004 prescribes (size, finder and timing patterns).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zbar.h>

#include <random>

#include "core/common/error.hpp"
#include "core/headset/pairing_qr.hpp"
#include "core/headset/pairing_token.hpp"

namespace hg::headset {
namespace {

/// Decodes the symbol with ZBar from an 8-bit image, `scale` pixels per module and a 4-module
/// quiet zone; every decoded text.
std::vector<std::string> zbarDecode(const QrBitmap& qr, int scale = 4) {
  const int quiet = 4;
  const int side = (qr.size + 2 * quiet) * scale;
  std::vector<unsigned char> pixels(static_cast<std::size_t>(side) * side, 255);
  for (int r = 0; r < qr.size; ++r)
    for (int c = 0; c < qr.size; ++c)
      if (qr.dark(r, c))
        for (int y = 0; y < scale; ++y)
          for (int x = 0; x < scale; ++x)
            pixels[((quiet + r) * scale + y) * side + (quiet + c) * scale + x] = 0;
  zbar::ImageScanner scanner;
  scanner.set_config(zbar::ZBAR_NONE, zbar::ZBAR_CFG_ENABLE, 0);
  scanner.set_config(zbar::ZBAR_QRCODE, zbar::ZBAR_CFG_ENABLE, 1);
  zbar::Image image(side, side, "Y800", pixels.data(), pixels.size());
  scanner.scan(image);
  std::vector<std::string> texts;
  for (auto symbol = image.symbol_begin(); symbol != image.symbol_end(); ++symbol)
    texts.push_back(symbol->get_data());
  image.set_data(nullptr, 0);
  return texts;
}

/// The 7×7 finder pattern at (row, column): dark ring, light ring, dark 3×3 core.
bool finderAt(const QrBitmap& qr, int row, int column) {
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 7; ++c) {
      const int ring = std::max(std::abs(r - 3), std::abs(c - 3));
      if (qr.dark(row + r, column + c) != (ring != 2)) return false;
    }
  return true;
}

TEST(PairingQr, DecodesBackToThePairingUrl) {
  for (const std::string page : {"http://127.0.0.1:8765/", "https://192.168.178.23:8765/"}) {
    const std::string url = pairingUrl(page, newToken());
    const QrBitmap qr = encodeQr(url);
    EXPECT_THAT(zbarDecode(qr), ::testing::ElementsAre(url)) << url;
  }
  EXPECT_EQ(pairingUrl("http://127.0.0.1:8765/", "ab12"), "http://127.0.0.1:8765/#token=ab12");
}

TEST(PairingQr, RandomTextsRoundTripAtAnyScale) {
  std::mt19937 rng(18004);
  std::uniform_int_distribution<int> length(1, 200), byte(0x20, 0x7e), scale(2, 6);
  for (int i = 0; i < 20; ++i) {
    std::string text(static_cast<std::size_t>(length(rng)), ' ');
    for (char& ch : text) ch = static_cast<char>(byte(rng));
    const QrBitmap qr = encodeQr(text);
    EXPECT_THAT(zbarDecode(qr, scale(rng)), ::testing::ElementsAre(text)) << "case " << i;
  }
}

TEST(PairingQr, SymbolHasTheStandardStructure) {
  const QrBitmap qr = encodeQr(pairingUrl("http://127.0.0.1:8765/", newToken()));
  ASSERT_EQ(qr.modules.size(), static_cast<std::size_t>(qr.size) * qr.size);
  EXPECT_EQ((qr.size - 17) % 4, 0) << "a QR symbol is 17 + 4·version modules wide";
  EXPECT_GE(qr.size, 21);
  EXPECT_TRUE(finderAt(qr, 0, 0));
  EXPECT_TRUE(finderAt(qr, 0, qr.size - 7));
  EXPECT_TRUE(finderAt(qr, qr.size - 7, 0));
  for (int i = 8; i < qr.size - 8; ++i) {
    EXPECT_EQ(qr.dark(6, i), i % 2 == 0) << "horizontal timing pattern, column " << i;
    EXPECT_EQ(qr.dark(i, 6), i % 2 == 0) << "vertical timing pattern, row " << i;
  }
  EXPECT_TRUE(qr.dark(qr.size - 8, 8)) << "the dark module";
}

TEST(PairingQr, RefusesWhatNoQrCodeHolds) {
  try {
    encodeQr("");
    FAIL() << "an empty text must be refused";
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(), "<input>: qr: nothing to encode");
  }
  try {
    encodeQr(std::string(4000, 'x'));
    FAIL() << "4000 bytes must be refused";
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(),
                 "<input>: qr: cannot encode 4000 bytes: a QR code at level M holds at most 2331");
  }
}

}  // namespace
}  // namespace hg::headset
