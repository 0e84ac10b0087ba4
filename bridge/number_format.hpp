#pragma once
/// Numbers as the user's locale writes them: QLocale(), the default that installTranslators()
/// sets from the interface language, without group separators, as the spin boxes show them
/// ("677,6" in German, "677.6" in English).

#include <QString>

namespace hg {

/// `value` with `decimals` digits after the decimal separator, in the user's locale.
QString localNumber(double value, int decimals);
/// The fewest decimals, from `at_least` to `at_most`, at which `a` and `b` no longer print alike
/// (a fitness of 0.297 against a limit of 0.3 needs three: "0.297" and "0.300").
int decimalsToTell(double a, double b, int at_least, int at_most = 4);

}  // namespace hg
