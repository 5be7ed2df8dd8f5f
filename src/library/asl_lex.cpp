// ASL-LEX 2.0 handshape counts (asl_lex.h; handshape-reference §1.5).

#include "handshape/library/asl_lex.h"

#include <array>
#include <numeric>

namespace handshape {
namespace {

constexpr std::array<AslLexHandshape, 58> kInventory = {{
    {"1", 273},        {"open_b", 234},   {"s", 164},
    {"a", 164},        {"curved_5", 145}, {"5", 138},
    {"baby_o", 114},   {"c", 104},        {"f", 103},
    {"flat_b", 95},    {"o", 85},         {"h", 72},
    {"closed_b", 71},  {"v", 68},         {"open_8", 64},
    {"bent_1", 57},    {"p", 55},         {"y", 52},
    {"flat_o", 52},    {"l", 51},         {"flatspread_5", 50},
    {"g", 47},         {"bent_v", 38},    {"4", 34},
    {"r", 32},         {"curved_v", 31},  {"i", 28},
    {"curved_l", 28},  {"flat_1", 26},    {"flat_h", 25},
    {"3", 25},         {"8", 21},         {"d", 20},
    {"bent_l", 16},    {"w", 14},         {"e", 14},
    {"horns", 13},     {"flat_v", 12},    {"spread_open_e", 11},
    {"stacked_5", 10}, {"open_h", 10},    {"curved_1", 9},
    {"ily", 8},        {"flat_m", 7},     {"open_e", 6},
    {"curved_h", 4},   {"flat_n", 4},     {"flat_horns", 3},
    {"flat_4", 3},     {"curved_4", 3},   {"goody_goody", 2},
    {"open_f", 2},     {"t", 1},          {"7", 1},
    {"flat_ily", 1},   {"closed_e", 1},   {"k", 1},
    {"spread_e", 1},
}};

}  // namespace

std::span<const AslLexHandshape> aslLexInventory() { return kInventory; }

int aslLexSignCount() {
  return std::accumulate(kInventory.begin(), kInventory.end(), 0,
                         [](int sum, const AslLexHandshape& h) { return sum + h.signs; });
}

}  // namespace handshape
