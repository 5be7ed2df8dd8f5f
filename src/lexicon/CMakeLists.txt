# libpq from Debian's libpq-dev: the PostgreSQL backend (a team lexicon).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET GLOBAL libpq)
# libsodium from Debian's libsodium-dev: Argon2id password hashes, session
# tokens (docs/studio.md, "Accounts").
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET GLOBAL libsodium)

add_library(handshape_lexicon
  accounts.cpp
  handshape_metric.cpp
  lexicon.cpp
  lexicon_exchange.cpp
  migrations.cpp
  pg_migrations.cpp
  pg_util.cpp
  postgres_store.cpp
  sqlite_store.cpp
  sqlite_util.cpp
)
add_library(handshape::lexicon ALIAS handshape_lexicon)
# handshape::notation: every revision stores its notation (docs/notation.md).
target_link_libraries(handshape_lexicon PUBLIC handshape::handshape
                      PRIVATE handshape::notation
                      PRIVATE SQLite::SQLite3 PkgConfig::LIBPQ PkgConfig::SODIUM)
handshape_set_warnings(handshape_lexicon)
