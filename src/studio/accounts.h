#pragma once
// The studio's side of accounts (docs/studio.md, "Accounts", "Security"):
// the session cookie, the CSRF header, and which API requests need which.
// The lexicon keeps the users, sessions and reviews (lexicon/accounts.h).

#include "handshape/lexicon/lexicon.h"

#include <nlohmann/json.hpp>

#include <httplib.h>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace handshape::studio_detail {

inline constexpr std::string_view kSessionCookie = "handshape_session";
inline constexpr std::string_view kCsrfHeader = "X-CSRF-Token";

/// The value of cookie `name` in the request's Cookie header; "" if absent.
std::string cookieValue(const httplib::Request& req, std::string_view name);

/// Set-Cookie for a new session: HttpOnly (page scripts cannot read it) and
/// SameSite=Strict (a browser never sends it with a request another site
/// starts). No Max-Age: the lexicon ends the session; the cookie goes with
/// the browser.
std::string sessionCookie(const Session& session);
/// Set-Cookie that removes the session cookie (signing out).
std::string clearedSessionCookie();

/// Compares secrets in time independent of where they differ.
bool sameSecret(std::string_view a, std::string_view b);

nlohmann::json userJson(const User& user);
nlohmann::json reviewJson(const Review& review);
/// What /api/login and /api/me answer for a session.
nlohmann::json sessionJson(const Session& session);

/// API paths answered without a session: health, sign-in, "who am I".
bool isPublicApiPath(const std::string& path);

/// For an /api/ request in accounts mode: nullopt and `*session` set when it
/// may go on (a public path, with or without a session), or why not
/// (status, message): 401 without a valid session, 403 for a write whose
/// X-CSRF-Token header is not the session's.
/// The HTTP status for a lexicon failure: 400 bad input, 404, 409, 503
/// busy or unavailable, 401, 403, else 500.
int httpStatus(LexiconErrorKind kind);

std::optional<std::pair<int, std::string>> accountRefusal(const Lexicon& lexicon,
                                                          const httplib::Request& req,
                                                          std::optional<Session>* session);

/// The session of the request this thread is handling, or null (single-user
/// mode, or a public path without one). The dispatcher sets it for the
/// duration of one handler call; requests are handled one per thread.
const Session* currentSession();
class ScopedSession {
 public:
  explicit ScopedSession(const Session* session);
  ScopedSession(const ScopedSession&) = delete;
  ScopedSession& operator=(const ScopedSession&) = delete;
  ~ScopedSession();

 private:
  const Session* previous_;
};

}  // namespace handshape::studio_detail
