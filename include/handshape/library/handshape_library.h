#pragma once
// The handshape library: named, checked handshapes (docs/handshapes.md) and
// name resolution across inventories.
//
// The built-in library is the data in data/handshapes/*.json, embedded into
// the program at build time, so tools and the WebAssembly studio need no data
// path. Other library files can be loaded instead.
//
// Names resolve case-insensitively. "asl-lex:flat_b", "slpaa:bent B",
// "letter:d" name one inventory; a bare name is looked up in the order id,
// letter, number, asl-lex, slpaa, common, hamnosys, and the first inventory
// that has it wins (so "bent_v" is ASL-LEX's clawed V, while "bent V" is
// SLPAA's MCP-bent V: the naming trap, handshape-reference §1).

#include "handshape/core/result.h"
#include "handshape/library/library_entry.h"

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

/// One way a name matched an entry.
struct NameMatch {
  const LibraryEntry* entry = nullptr;
  Inventory inventory = Inventory::Id;
  std::string name;  ///< as written in the entry
};

class HandshapeLibrary {
 public:
  /// Builds a library from entries. Checks that ids are unique, that each
  /// inventory's names are unique (ignoring case), and that every
  /// same_handshape_as names an entry with its own handshape, whose controls
  /// it then takes.
  static Result<HandshapeLibrary> create(std::vector<LibraryEntry> entries);
  /// Parses library files (text, and a label for messages) and merges them.
  struct Source {
    std::string label;
    std::string text;
  };
  static Result<HandshapeLibrary> fromSources(std::span<const Source> sources);
  /// The library built into the program. Asserts that it loads (tests check
  /// every entry).
  static const HandshapeLibrary& builtin();
  /// The embedded data files, as sources.
  static std::span<const Source> builtinSources();

  const std::vector<LibraryEntry>& entries() const { return entries_; }
  const LibraryEntry* findId(std::string_view id) const;

  /// Every match of a name, best first (the precedence above). A name with an
  /// inventory prefix ("asl-lex:d") only matches that inventory.
  std::vector<NameMatch> matches(std::string_view name) const;
  /// The best match, or an error "unknown handshape 'xyz'; did you mean: ...".
  Result<const LibraryEntry*> resolve(std::string_view name) const;
  /// Up to `count` names (with their inventory prefix where the bare name
  /// would resolve elsewhere) closest to `name` by edit distance.
  std::vector<std::string> suggestions(std::string_view name, int count = 5) const;

 private:
  std::vector<LibraryEntry> entries_;
};

/// Levenshtein distance between two strings, ignoring ASCII case.
int editDistance(std::string_view a, std::string_view b);

}  // namespace handshape
