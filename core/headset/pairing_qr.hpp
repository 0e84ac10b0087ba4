#pragma once
/// The pairing QR code: the web client's URL with `#token=T` (PROTOCOL.md, "Web client") as a
/// QR symbol a headset scans, made by OpenCV's QRCodeEncoder behind a plain bitmap (OpenCV stays
/// out of this header).

#include <cstdint>
#include <string>
#include <vector>

namespace hg::headset {

/// A QR symbol without its quiet zone: `size`×`size` modules, row-major, 1 = dark.
struct QrBitmap {
  int size = 0;
  std::vector<std::uint8_t> modules;

  bool dark(int row, int column) const { return modules[row * size + column] != 0; }
};

/// The symbol for `text` (byte mode, error correction level M). Throws LoadError (element
/// "qr") when the text is empty or too long for a QR code.
QrBitmap encodeQr(const std::string& text);

/// The URL a headset opens to pair: `page_url` (the server's http(s) page, ending in '/') with
/// the token in the fragment, which never reaches server logs.
std::string pairingUrl(const std::string& page_url, const std::string& token);

}  // namespace hg::headset
