#pragma once
// ASL-LEX 2.0's handshape inventory with the number of signs that use each
// handshape (Caselli, Sehyr, Cohen-Goldberg & Emmorey; Sehyr et al. 2021,
// JDSDE 26:263), as tabulated in handshape-reference §1.5 from
// ASL-LEX/asl-lex @ 6c9c5087, signdata-11-5-20.csv: 58 labels, 2,723 signs.
// ASL-LEX is CC BY-NC 4.0; these counts are used as reference figures (the
// library's coverage, docs/handshapes.md), with attribution.

#include <span>
#include <string_view>

namespace handshape {

struct AslLexHandshape {
  std::string_view code;  ///< the Handshape.2.0 label
  int signs;              ///< signs coded with it
};

/// The 58 labels, most used first.
std::span<const AslLexHandshape> aslLexInventory();
/// Signs in ASL-LEX 2.0 (the sum of the counts): 2,723.
int aslLexSignCount();

}  // namespace handshape
