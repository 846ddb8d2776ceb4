// mop::learn: a confusion matrix with one error in four samples has accuracy 3/4.
#include <cstdio>

#include "mop/learn/metrics.hpp"

int main() {
  mop::learn::ConfusionMatrix m(2);
  m.add(0, 0);
  m.add(0, 0);
  m.add(1, 1);
  m.add(1, 0);
  std::printf("learn: overall %.3f, normalised %.3f\n", m.overallAccuracy(),
              m.normalizedAccuracy());
  return m.overallAccuracy() == 0.75 && m.normalizedAccuracy() == 0.75 ? 0 : 1;
}
