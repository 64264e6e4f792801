// A program whose static constructor already runs code of the build's widest lanes. Run on a
// CPU without that ISA (under qemu in the test), the start-up check must stop it first with
// its message; without the check it would die of SIGILL.
#include <cstdio>

#include "tessera/simd/lanes.h"

namespace {

struct WideLanesAtStartup {
    float sum = 0;
    WideLanesAtStartup() {
        using F = tessera::simd::FloatN;
        float values[tessera::simd::kWidth];
        (F::iota() * F(2.0f) + F(1.0f)).store(values);
        for (float v : values) sum += v;
    }
};
WideLanesAtStartup startup;

}  // namespace

int main() {
    std::printf("probe ran, sum %g\n", startup.sum);
    return 0;
}
