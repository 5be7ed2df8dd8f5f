#include "accounts.h"

namespace handshape::studio_detail {
namespace {

thread_local const Session* t_session = nullptr;

bool changesState(const std::string& method) {
  return method == "POST" || method == "PUT" || method == "DELETE" || method == "PATCH";
}

}  // namespace

std::string cookieValue(const httplib::Request& req, std::string_view name) {
  const std::string cookies = req.get_header_value("Cookie");
  for (std::size_t start = 0; start < cookies.size();) {
    std::size_t end = cookies.find(';', start);
    if (end == std::string::npos) end = cookies.size();
    std::string_view item(cookies.data() + start, end - start);
    while (item.starts_with(' ')) item.remove_prefix(1);
    if (item.starts_with(name) && item.size() > name.size() && item[name.size()] == '=')
      return std::string(item.substr(name.size() + 1));
    start = end + 1;
  }
  return {};
}

std::string sessionCookie(const Session& session) {
  return std::string(kSessionCookie) + "=" + session.token + "; Path=/; HttpOnly; SameSite=Strict";
}

std::string clearedSessionCookie() {
  return std::string(kSessionCookie) + "=; Path=/; HttpOnly; SameSite=Strict; Max-Age=0";
}

bool sameSecret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

nlohmann::json userJson(const User& user) {
  return {{"name", user.name},
          {"role", std::string(name(user.role))},
          {"created_at", user.created_at},
          {"disabled", user.disabled}};
}

nlohmann::json reviewJson(const Review& review) {
  return {{"revision", review.revision},
          {"reviewer", review.reviewer},
          {"verdict", std::string(name(review.verdict))},
          {"comment", review.comment},
          {"created_at", review.created_at}};
}

nlohmann::json sessionJson(const Session& session) {
  return {{"accounts", true},
          {"user", {{"name", session.user.name}, {"role", std::string(name(session.user.role))}}},
          {"csrf_token", session.csrf_token},
          {"expires_at", session.expires_at}};
}

bool isPublicApiPath(const std::string& path) {
  // The HamNoSys font holds no lexicon data; the page's notation panel may
  // load it before anyone signs in (docs/studio.md, "Notation").
  return path == "/api/health" || path == "/api/login" || path == "/api/me" ||
         path == "/api/notation/font";
}

// The HTTP status a lexicon failure is answered with (docs/studio.md,
// "Errors and limits").
int httpStatus(LexiconErrorKind kind) {
  switch (kind) {
    case LexiconErrorKind::BadInput:
      return 400;
    case LexiconErrorKind::NotFound:
      return 404;
    case LexiconErrorKind::Conflict:
      return 409;
    case LexiconErrorKind::Busy:
      return 503;
    case LexiconErrorKind::CorruptRow:
      return 500;
    case LexiconErrorKind::Storage:
      return 500;
    case LexiconErrorKind::Unavailable:
      return 503;
    case LexiconErrorKind::Unauthenticated:
      return 401;
    case LexiconErrorKind::Forbidden:
      return 403;
  }
  return 500;
}

std::optional<std::pair<int, std::string>> accountRefusal(const Lexicon& lexicon,
                                                          const httplib::Request& req,
                                                          std::optional<Session>* session) {
  session->reset();
  const std::string token = cookieValue(req, kSessionCookie);
  if (!token.empty()) {
    LexiconResult<Session> found = lexicon.session(token);
    if (found) {
      *session = std::move(found).value();
    } else if (found.kind() != LexiconErrorKind::Unauthenticated) {
      return std::pair{httpStatus(found.kind()), found.error()};
    }
  }
  if (isPublicApiPath(req.path)) return std::nullopt;
  if (!*session)
    return std::pair{401, std::string("sign in first (POST /api/login): this studio has "
                                      "accounts, and the request has no valid session")};
  // The cookie alone proves nothing for a write: a browser could attach it
  // to a request another page started. The CSRF token is only known to the
  // studio's own page (from /api/login or /api/me).
  if (changesState(req.method) &&
      !sameSecret(req.get_header_value(std::string(kCsrfHeader).c_str()), (*session)->csrf_token))
    return std::pair{403, "a write needs the session's " + std::string(kCsrfHeader) +
                              " header (from /api/login or /api/me)"};
  return std::nullopt;
}

const Session* currentSession() { return t_session; }

ScopedSession::ScopedSession(const Session* session) : previous_(t_session) { t_session = session; }
ScopedSession::~ScopedSession() { t_session = previous_; }

}  // namespace handshape::studio_detail
