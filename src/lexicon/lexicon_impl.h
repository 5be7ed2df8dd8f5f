#pragma once
// Lexicon's state, shared by lexicon.cpp (signs) and accounts.cpp (users,
// sessions, reviews).

#include "handshape/lexicon/lexicon.h"

#include "lexicon_store.h"
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

namespace handshape {

namespace lexicon_detail {
/// The Argon2id hashes and verifications running now (accounts.cpp bounds
/// them).
struct HashingGate {
  std::mutex mutex;
  std::condition_variable done;
  int running = 0;
};
}  // namespace lexicon_detail

struct Lexicon::Impl {
  std::unique_ptr<lexicon_detail::LexiconStore> store;
  HandshapeMetric metric;
  std::function<std::string()> clock;
  PasswordHashing hashing;  // resolved: never zero
  std::int64_t session_seconds = 0;
  // An Argon2id hash of a random password, made on first need with the same
  // cost as real ones: authenticate verifies against it for an unknown name,
  // so an unknown name takes as long as a wrong password.
  mutable std::once_flag decoy_once;
  mutable std::string decoy_hash;
  mutable lexicon_detail::HashingGate hashing_gate;
};

namespace lexicon_detail {
/// sodium_init, and the settings' account parameters checked and resolved
/// (zero costs become libsodium's interactive limits).
Status initAccounts(const LexiconSettings& settings, PasswordHashing* hashing,
                    std::int64_t* session_seconds);
}  // namespace lexicon_detail

}  // namespace handshape
