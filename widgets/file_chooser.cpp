#include "file_chooser.h"

#include <QFileDialog>

namespace waymark::widgets {

QFileDialog* openFileChooser(QWidget* parent, const FileChooserSpec& spec,
                             std::function<void(const QString&)> chosen) {
  auto* d = new QFileDialog(parent, spec.title, spec.start, spec.filter);
  d->setObjectName(spec.object_name);
  d->setAttribute(Qt::WA_DeleteOnClose);
  d->setOption(QFileDialog::DontUseNativeDialog);
  d->setAcceptMode(spec.save ? QFileDialog::AcceptSave : QFileDialog::AcceptOpen);
  d->setFileMode(spec.save ? QFileDialog::AnyFile : QFileDialog::ExistingFile);
  d->setModal(false);
  QObject::connect(d, &QFileDialog::fileSelected, d,
                   [chosen = std::move(chosen)](const QString& f) {
                     if (!f.isEmpty()) chosen(f);
                   });
  d->show();
  d->raise();
  d->activateWindow();
  return d;
}

}  // namespace waymark::widgets
