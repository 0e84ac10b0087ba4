#pragma once
/// The workstation's TLS identity for a headset server on a LAN address: a self-signed
/// certificate and key generated once (OpenSSL, EC P-256, 10 years) and kept in a folder
/// (default `$XDG_DATA_HOME/handguide/tls`, else `~/.local/share/handguide/tls`). The operator
/// compares its SHA-256 fingerprint, shown by `serve` and the app, with the one the headset shows.

#include <filesystem>
#include <string>
#include <vector>

namespace hg::server {

struct TlsIdentity {
  std::string certificate_pem, key_pem;
  std::string fingerprint;  ///< SHA-256 of the DER certificate, "AB:CD:…"
  std::filesystem::path folder;
};

/// The default folder (see above).
std::filesystem::path defaultTlsFolder();

/// Loads `folder`/cert.pem and key.pem, or creates them (key mode 0600) for `names` (DNS names
/// or IP addresses written into the certificate's subjectAltName). Throws std::runtime_error
/// naming the file on failure.
TlsIdentity loadOrCreateTlsIdentity(const std::filesystem::path& folder,
                                    const std::vector<std::string>& names);

}  // namespace hg::server
