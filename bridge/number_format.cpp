#include "bridge/number_format.hpp"

#include <QLocale>
#include <cmath>

namespace hg {

QString localNumber(double value, int decimals) {
  QLocale locale;
  locale.setNumberOptions(locale.numberOptions() | QLocale::OmitGroupSeparator);
  return locale.toString(value, 'f', decimals);
}

int decimalsToTell(double a, double b, int at_least, int at_most) {
  int decimals = at_least;
  while (decimals < at_most) {
    const double scale = std::pow(10.0, decimals);
    if (std::round(a * scale) != std::round(b * scale)) break;
    ++decimals;
  }
  return decimals;
}

}  // namespace hg
