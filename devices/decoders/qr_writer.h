// QR symbol encoding through Debian's libqrencode (an encoder independent of Waymark's decoder):
// test symbols for every version × level × mask, and printable landmark and target codes.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "qr/bit_matrix.h"
#include "qr/version.h"

namespace waymark::dev {

enum class QrInputMode { kAuto, kNumeric, kAlphanumeric, kByte, kKanji };

struct QrWriteRequest {
  std::string data;  // bytes to encode (UTF-8 text, Shift_JIS for kanji, …)
  int version = 0;   // 0 = smallest that fits; otherwise at least this version
  qr::EcLevel level = qr::EcLevel::kM;
  int mask = -1;  // −1 = the encoder's choice (lowest penalty), else 0–7
  QrInputMode mode = QrInputMode::kAuto;
  int eci = -1;             // ≥ 0 writes an ECI header before the data
  bool fnc1_first = false;  // GS1
};

/// Encodes one symbol. Fails when the data does not fit or the encoder refuses it.
Status writeQr(const QrWriteRequest& req, qr::BitMatrix& out);

/// The symbol with the largest modules for a given printed size: the smallest version that holds
/// the data, at the strongest error-correction level that still fits that version.
Status writeQrLargestModules(const std::string& data, qr::BitMatrix& out,
                             qr::EcLevel* level = nullptr);

/// Splits the data over `count` symbols with structured-append headers (libqrencode splits
/// evenly); each part at version `version`.
Status writeQrStructured(const std::string& data, int version, qr::EcLevel level,
                         std::vector<qr::BitMatrix>& out);

}  // namespace waymark::dev
