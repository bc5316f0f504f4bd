#include "decoders/qr_writer.h"

#include <qrencode.h>

#include <cerrno>
#include <cstring>
#include <memory>

// Exported by libqrencode 4 (declared in its internal header): encode with a fixed mask.
extern "C" QRcode* QRcode_encodeMask(QRinput* input, int mask);

namespace waymark::dev {
namespace {

QRecLevel toQr(qr::EcLevel l) {
  switch (l) {
    case qr::EcLevel::kL:
      return QR_ECLEVEL_L;
    case qr::EcLevel::kM:
      return QR_ECLEVEL_M;
    case qr::EcLevel::kQ:
      return QR_ECLEVEL_Q;
    case qr::EcLevel::kH:
      return QR_ECLEVEL_H;
  }
  return QR_ECLEVEL_M;
}

qr::BitMatrix toMatrix(const QRcode* c) {
  qr::BitMatrix m(c->width);
  for (int y = 0; y < c->width; ++y)
    for (int x = 0; x < c->width; ++x) m.set(x, y, c->data[y * c->width + x] & 1);
  return m;
}

Status fail(const char* what) {
  return {StatusCode::kInvalidArgument, std::string(what) + ": " + std::strerror(errno),
          "qrencode"};
}

}  // namespace

Status writeQr(const QrWriteRequest& req, qr::BitMatrix& out) {
  std::unique_ptr<QRinput, void (*)(QRinput*)> in(QRinput_new2(req.version, toQr(req.level)),
                                                  QRinput_free);
  if (!in) return fail("cannot create input");
  if (req.fnc1_first && QRinput_setFNC1First(in.get()) != 0) return fail("FNC1");
  if (req.eci >= 0 && QRinput_appendECIheader(in.get(), static_cast<unsigned>(req.eci)) != 0)
    return fail("ECI header");
  const auto* bytes = reinterpret_cast<const unsigned char*>(req.data.data());
  const int n = static_cast<int>(req.data.size());
  if (req.mode == QrInputMode::kAuto && req.mask < 0 && req.eci < 0 && !req.fnc1_first) {
    // libqrencode splits the text into numeric / alphanumeric / byte segments itself.
    QRcode* c = QRcode_encodeString(req.data.c_str(), req.version, toQr(req.level), QR_MODE_8, 1);
    if (!c) return fail("encode");
    out = toMatrix(c);
    QRcode_free(c);
    return Status::ok();
  }
  const QRencodeMode mode = req.mode == QrInputMode::kNumeric        ? QR_MODE_NUM
                            : req.mode == QrInputMode::kAlphanumeric ? QR_MODE_AN
                            : req.mode == QrInputMode::kKanji        ? QR_MODE_KANJI
                                                                     : QR_MODE_8;
  const int rc = QRinput_append(in.get(), mode, n, bytes);
  if (rc != 0) return fail("data not valid for the mode");
  QRcode* c = QRcode_encodeMask(in.get(), req.mask);
  if (!c) return fail("encode");
  out = toMatrix(c);
  QRcode_free(c);
  return Status::ok();
}

Status writeQrLargestModules(const std::string& data, qr::BitMatrix& out, qr::EcLevel* level) {
  int best_v = 99;
  for (qr::EcLevel l : {qr::EcLevel::kH, qr::EcLevel::kQ, qr::EcLevel::kM, qr::EcLevel::kL}) {
    QrWriteRequest req;
    req.data = data;
    req.level = l;
    qr::BitMatrix m;
    if (!writeQr(req, m)) continue;
    const int v = qr::versionForDimension(m.dim());
    if (v < best_v) {  // levels are tried strongest first, so ties keep the stronger one
      best_v = v;
      out = m;
      if (level) *level = l;
    }
  }
  if (best_v == 99)
    return {StatusCode::kInvalidArgument, "data does not fit any QR symbol", "qrencode"};
  return Status::ok();
}

Status writeQrStructured(const std::string& data, int version, qr::EcLevel level,
                         std::vector<qr::BitMatrix>& out) {
  out.clear();
  QRcode_List* list = QRcode_encodeString8bitStructured(data.c_str(), version, toQr(level));
  if (!list) return fail("structured encode");
  for (QRcode_List* e = list; e; e = e->next) out.push_back(toMatrix(e->code));
  QRcode_List_free(list);
  return Status::ok();
}

}  // namespace waymark::dev
