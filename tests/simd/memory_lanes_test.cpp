// The memory operations of the lane types: unaligned load/store, lane(), gathers and masked
// stores, each against the width-1 operation applied lane by lane.
#include <sys/mman.h>
#include <unistd.h>

#include "simd/lane_check.h"

namespace tessera::simd::test {
namespace {

template <class W>
class MemoryLanes : public ::testing::Test {};
TYPED_TEST_SUITE(MemoryLanes, Widths, WidthName);

// A recognisable value per slot, different from anything stored: NaNs with a payload.
inline uint32_t sentinel(size_t i) { return 0x7fa00000u + uint32_t(i); }

template <class T>
T from_bits_as(uint32_t u) {
    T t;
    std::memcpy(&t, &u, 4);
    return t;
}
template <class T>
uint32_t bits_as(T t) {
    uint32_t u;
    std::memcpy(&u, &t, 4);
    return u;
}

// Loads from and stores to every misalignment; the store must write exactly its N slots.
template <class Lanes, class Scalar>
void check_load_store(std::mt19937& rng, Scalar (*random)(std::mt19937&)) {
    constexpr int N = Lanes::lanes;
    for (int offset = 0; offset < 2 * N + 1; ++offset) {
        std::vector<Scalar> in(3 * N + 1);
        for (auto& x : in) x = random(rng);
        const Lanes v = Lanes::load(in.data() + offset);
        for (int i = 0; i < N; ++i)
            ASSERT_EQ(bits_as(v.lane(i)), bits_as(in[offset + i])) << offset << ' ' << i;

        std::vector<Scalar> out(3 * N + 1);
        for (size_t i = 0; i < out.size(); ++i) out[i] = from_bits_as<Scalar>(sentinel(i));
        v.store(out.data() + offset);
        for (size_t i = 0; i < out.size(); ++i) {
            const bool inside = int(i) >= offset && int(i) < offset + N;
            ASSERT_EQ(bits_as(out[i]), inside ? bits_as(in[i]) : sentinel(i))
                << "offset " << offset << " slot " << i;
        }
    }
}

TYPED_TEST(MemoryLanes, FloatLoadStoreUnaligned) {
    std::mt19937 rng(__LINE__);
    check_load_store<Float<TypeParam::value>, float>(rng, random_float);
}
TYPED_TEST(MemoryLanes, IntLoadStoreUnaligned) {
    std::mt19937 rng(__LINE__);
    check_load_store<Int<TypeParam::value>, int32_t>(rng, random_int);
}

// lane(i) agrees with store() for every lane, including NaN payloads.
TYPED_TEST(MemoryLanes, LaneMatchesStore) {
    constexpr int N = TypeParam::value;
    const auto [f, k] = make_cases(__LINE__, kRandomRows, floats(), ints());
    for (size_t r = 0; r + N <= f.size(); r += N) {
        float fs[N];
        int32_t ks[N];
        const Float<N> fv = Float<N>::load(&f[r]);
        const Int<N> kv = Int<N>::load(&k[r]);
        fv.store(fs);
        kv.store(ks);
        for (int i = 0; i < N; ++i) {
            ASSERT_EQ(bits_of(fv.lane(i)), bits_of(fs[i]));
            ASSERT_EQ(bits_of(fv.lane(i)), bits_of(f[r + i]));
            ASSERT_EQ(kv.lane(i), ks[i]);
        }
    }
}

// A table with every special value in it, read through random indices; the second pass reads
// around the middle of the table with negative indices, which must be sign-extended.
TYPED_TEST(MemoryLanes, GatherFloat) {
    constexpr int N = TypeParam::value;
    std::mt19937 rng(__LINE__);
    std::vector<float> table = special_floats();
    while (table.size() < 1021) table.push_back(random_float(rng));
    const int32_t size = int32_t(table.size());
    const float* base = table.data();
    EXPECT_TRUE(lanes_match<N>([base](auto i) { return gather(base, i); },
                               make_cases(__LINE__, kRandomRows, indices(0, size))));
    const float* middle = table.data() + size / 2;
    EXPECT_TRUE(lanes_match<N>([middle](auto i) { return gather(middle, i); },
                               make_cases(__LINE__, kRandomRows, indices(-size / 2, size / 2))));
}
TYPED_TEST(MemoryLanes, GatherInt) {
    constexpr int N = TypeParam::value;
    std::mt19937 rng(__LINE__);
    std::vector<int32_t> table = special_ints();
    while (table.size() < 1021) table.push_back(random_int(rng));
    const int32_t size = int32_t(table.size());
    const int32_t* base = table.data();
    EXPECT_TRUE(lanes_match<N>([base](auto i) { return gather(base, i); },
                               make_cases(__LINE__, kRandomRows, indices(0, size))));
    const int32_t* middle = table.data() + size / 2;
    EXPECT_TRUE(lanes_match<N>([middle](auto i) { return gather(middle, i); },
                               make_cases(__LINE__, kRandomRows, indices(-size / 2, size / 2))));
}
// A masked gather reads the active lanes only, the others giving 0: against width 1 on random
// masks, and with an inactive lane's index far outside the table (which the sanitizers would see
// read).
TYPED_TEST(MemoryLanes, GatherIntMasked) {
    constexpr int N = TypeParam::value;
    std::mt19937 rng(__LINE__);
    std::vector<int32_t> table = special_ints();
    while (table.size() < 1021) table.push_back(random_int(rng));
    const int32_t size = int32_t(table.size());
    const int32_t* base = table.data();
    EXPECT_TRUE(lanes_match<N>([base](auto m, auto i) { return gather(base, i, m); },
                               make_cases(__LINE__, kRandomRows, bits(), indices(0, size))));
    for (uint32_t p : mask_patterns<N>(__LINE__)) {
        const Mask<N> m = Mask<N>::from_bits(p);
        const Int<N> i = select(m, Int<N>::iota(), Int<N>(1 << 28));
        const Int<N> got = gather(base, i, m);
        for (int l = 0; l < N; ++l)
            ASSERT_EQ(got.lane(l), (p >> l) & 1u ? table[size_t(l)] : 0) << "lane " << l;
    }
}

// A scatter writes the active lanes' values at their own (distinct) indices and nothing else:
// every mask pattern, lanes sent to a shuffled set of slots of a buffer of sentinels.
TYPED_TEST(MemoryLanes, ScatterIntWritesOnlyActiveLanes) {
    constexpr int N = TypeParam::value;
    std::mt19937 rng(__LINE__);
    for (uint32_t p : mask_patterns<N>(__LINE__)) {
        std::vector<int32_t> slots(4 * N);
        std::iota(slots.begin(), slots.end(), 0);
        std::shuffle(slots.begin(), slots.end(), rng);
        int32_t index[N], values[N];
        for (int l = 0; l < N; ++l) {
            index[l] = slots[size_t(l)];
            values[l] = random_int(rng);
        }
        std::vector<int32_t> got(4 * N), want(4 * N);
        for (size_t s = 0; s < got.size(); ++s) got[s] = want[s] = int32_t(sentinel(s));
        scatter(got.data(), Int<N>::load(index), Mask<N>::from_bits(p), Int<N>::load(values));
        for (int l = 0; l < N; ++l)
            if ((p >> l) & 1u) want[size_t(index[l])] = values[l];
        ASSERT_EQ(got, want) << "pattern 0x" << std::hex << p;
    }
}

// gather_pair reads each lane's slot and the one after it, with negative indices too; the last
// slot of the table is only ever read as a second word, so a read past the pair would be seen
// by the sanitizers.
TYPED_TEST(MemoryLanes, GatherPairReadsTwoNeighbours) {
    constexpr int N = TypeParam::value;
    std::mt19937 rng(__LINE__);
    std::vector<int32_t> table = special_ints();
    while (table.size() < 1021) table.push_back(random_int(rng));
    const int32_t size = int32_t(table.size());
    const int32_t* base = table.data();
    const auto first = [base](auto i) {
        decltype(i) a, b;
        gather_pair(base, i, a, b);
        return a;
    };
    const auto second = [base](auto i) {
        decltype(i) a, b;
        gather_pair(base, i, a, b);
        return b;
    };
    const auto rows = make_cases(__LINE__, kRandomRows, indices(0, size - 1));
    EXPECT_TRUE(lanes_match<N>(first, rows));
    EXPECT_TRUE(lanes_match<N>(second, rows));
    const int32_t* middle = table.data() + size / 2;
    const auto around = make_cases(__LINE__, kRandomRows, indices(-size / 2, size / 2 - 1));
    EXPECT_TRUE(lanes_match<N>(
        [middle](auto i) {
            decltype(i) a, b;
            gather_pair(middle, i, a, b);
            return b - a;
        },
        around));
    // Lane by lane against the table itself, not only against width 1.
    const Int<N> reversed = Int<N>(N - 1) - Int<N>::iota();
    Int<N> a, b;
    gather_pair(base, reversed, a, b);
    for (int i = 0; i < N; ++i) {
        EXPECT_EQ(a.lane(i), table[size_t(N - 1 - i)]);
        EXPECT_EQ(b.lane(i), table[size_t(N - i)]);
    }
}
// gather_quad reads each lane's slot and the three after it, bits unchanged (NaN payloads
// included), with negative indices too; the last three slots of the table are only ever read as
// later words, so a read past the four would be seen by the sanitizers.
TYPED_TEST(MemoryLanes, GatherQuadReadsFourNeighbours) {
    constexpr int N = TypeParam::value;
    std::mt19937 rng(__LINE__);
    std::vector<float> table;
    for (int32_t i : special_ints()) table.push_back(from_bits_as<float>(uint32_t(i)));
    while (table.size() < 1021) table.push_back(random_float(rng));
    const int32_t size = int32_t(table.size());
    for (int k = 0; k < 4; ++k) {
        const auto word = [k](const float* base) {
            return [base, k](auto i) {
                Float<decltype(i)::lanes> out[4];
                gather_quad(base, i, out);
                return out[k];
            };
        };
        const auto rows = make_cases(__LINE__ + k, kRandomRows, indices(0, size - 4));
        EXPECT_TRUE(lanes_match<N>(word(table.data()), rows)) << "word " << k;
        const auto around = make_cases(__LINE__ + k, kRandomRows, indices(-size / 2, size / 2 - 4));
        EXPECT_TRUE(lanes_match<N>(word(table.data() + size / 2), around)) << "word " << k;
    }
    // Lane by lane against the table itself, not only against width 1.
    const Int<N> reversed = Int<N>(N - 1) - Int<N>::iota();
    Float<N> out[4];
    gather_quad(table.data() + 3, reversed, out);
    for (int i = 0; i < N; ++i)
        for (int k = 0; k < 4; ++k)
            EXPECT_EQ(bits_as(out[k].lane(i)), bits_as(table[size_t(N - 1 - i + 3 + k)]))
                << "lane " << i << " word " << k;
}
TYPED_TEST(MemoryLanes, GatherLanesIndependently) {
    constexpr int N = TypeParam::value;
    float table[N];
    int32_t itable[N];
    for (int i = 0; i < N; ++i) {
        table[i] = float(100 + i);
        itable[i] = 100 + i;
    }
    // Reversed iota reads each lane's own slot.
    const Int<N> reversed = Int<N>(N - 1) - Int<N>::iota();
    const Float<N> f = gather(table, reversed);
    const Int<N> k = gather(itable, reversed);
    for (int i = 0; i < N; ++i) {
        EXPECT_EQ(f.lane(i), float(100 + N - 1 - i));
        EXPECT_EQ(k.lane(i), 100 + N - 1 - i);
    }
}

// Every mask pattern (random ones at 16) at every misalignment, into a buffer of sentinels: the
// result must equal width-1 store_masked lane by lane, and inactive slots keep their sentinel.
template <class Lanes, class Scalar>
void check_store_masked(Scalar (*random)(std::mt19937&)) {
    constexpr int N = Lanes::lanes;
    using Scalar1 = std::conditional_t<std::is_same_v<Scalar, float>, Float<1>, Int<1>>;
    std::mt19937 rng(N);
    const auto patterns = mask_patterns<N>(N);
    for (size_t k = 0; k < patterns.size(); ++k) {
        const uint32_t p = patterns[k];
        const int offset = int(k % (2 * N));
        Scalar values[N];
        for (auto& x : values) x = random(rng);
        std::vector<Scalar> got(3 * N), want(3 * N);
        for (size_t i = 0; i < got.size(); ++i)
            got[i] = want[i] = from_bits_as<Scalar>(sentinel(i));
        store_masked(got.data() + offset, Mask<N>::from_bits(p), Lanes::load(values));
        for (int i = 0; i < N; ++i)
            store_masked(want.data() + offset + i, Mask<1>::from_bits(p >> i), Scalar1(values[i]));
        for (size_t i = 0; i < got.size(); ++i)
            ASSERT_EQ(bits_as(got[i]), bits_as(want[i]))
                << "pattern 0x" << std::hex << p << std::dec << " offset " << offset << " slot "
                << i;
    }
}

TYPED_TEST(MemoryLanes, StoreMaskedFloat) {
    check_store_masked<Float<TypeParam::value>, float>(random_float);
}
TYPED_TEST(MemoryLanes, StoreMaskedInt) {
    check_store_masked<Int<TypeParam::value>, int32_t>(random_int);
}

// A masked store whose inactive lanes fall on an inaccessible page must not fault: it may not
// read or write those lanes at all (a read-modify-write of the whole vector would crash here).
// The active lanes are the prefix before the page boundary, as at the right end of a span.
template <class Lanes, class Scalar>
void check_store_masked_at_page_end() {
    constexpr int N = Lanes::lanes;
    const size_t page = size_t(sysconf(_SC_PAGESIZE));
    void* mem = mmap(nullptr, 2 * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(mem, MAP_FAILED);
    char* bytes = static_cast<char*>(mem);
    ASSERT_EQ(mprotect(bytes + page, page, PROT_NONE), 0);
    Scalar* end = reinterpret_cast<Scalar*>(bytes + page);
    Scalar values[N];
    for (int i = 0; i < N; ++i) values[i] = Scalar(i + 1);
    for (int active = 0; active <= N; ++active) {
        Scalar* p = end - active;
        std::fill(end - N, end, Scalar(-1));
        store_masked(p, Mask<N>::from_bits((1u << active) - 1), Lanes::load(values));
        for (int i = 0; i < active; ++i) ASSERT_EQ(p[i], Scalar(i + 1)) << active;
        for (Scalar* q = end - N; q < p; ++q) ASSERT_EQ(*q, Scalar(-1)) << active;
    }
    // The same with the inactive lanes before the start of an accessible page.
    ASSERT_EQ(mprotect(bytes, page, PROT_NONE), 0);
    ASSERT_EQ(mprotect(bytes + page, page, PROT_READ | PROT_WRITE), 0);
    for (int inactive = 0; inactive <= N; ++inactive) {
        Scalar* p = end - inactive;
        std::fill(end, end + N, Scalar(-1));
        const uint32_t full = (1u << N) - 1;
        store_masked(p, Mask<N>::from_bits(full & ~((1u << inactive) - 1)), Lanes::load(values));
        for (int i = inactive; i < N; ++i) ASSERT_EQ(p[i], Scalar(i + 1)) << inactive;
        for (Scalar* q = p + N; q < end + N; ++q) ASSERT_EQ(*q, Scalar(-1)) << inactive;
    }
    munmap(mem, 2 * page);
}

TYPED_TEST(MemoryLanes, StoreMaskedNeverTouchesInactiveLanes) {
    check_store_masked_at_page_end<Float<TypeParam::value>, float>();
    check_store_masked_at_page_end<Int<TypeParam::value>, int32_t>();
}

}  // namespace
}  // namespace tessera::simd::test
