//! Who may talk to the studio: with a token, only requests that carry it; without one, only pages on loopback names (so another web site cannot reach the studio through DNS rebinding or a cross-site request).
//!
//! The token is accepted as `Authorization: Bearer <token>` (the web app's API calls), as
//! `?token=<token>` (the URL the CLI prints, and WebSockets, which cannot set headers) or
//! as the `flexteam_token` cookie the server sets when a `?token=` was right, so that the
//! page's own script and style requests pass too. The cookie is `HttpOnly` and
//! `SameSite=Strict`: other sites' pages never send it.

use crate::{ApiError, AppState};
use axum::extract::{Query, Request, State};
use axum::http::{HeaderMap, HeaderValue, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::collections::HashMap;

const COOKIE: &str = "flexteam_token";

pub async fn check(State(state): State<AppState>, request: Request, next: Next) -> Response {
    match authorize(state.token(), &request) {
        Ok(set_cookie) => {
            let mut response = next.run(request).await;
            if let Some(cookie) = set_cookie {
                response.headers_mut().append(header::SET_COOKIE, cookie);
            }
            response
        }
        Err(e) if opens_a_page(&request) => refused_page(&e.message),
        Err(e) => e.into_response(),
    }
}

/// Whether a browser is opening a page (not the web app calling the API): it is told why
/// in a page, where the JSON error was shown raw.
fn opens_a_page(request: &Request) -> bool {
    !request.uri().path().starts_with("/api/")
        && request
            .headers()
            .get(header::ACCEPT)
            .and_then(|v| v.to_str().ok())
            .is_some_and(|v| v.contains("text/html"))
}

/// The refusal as a small page, with the status the API gives it.
fn refused_page(message: &str) -> Response {
    let text = message
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    let html = format!(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>flexteam: not allowed</title></head>\
         <body style=\"font-family: sans-serif; max-width: 40em; margin: 3em auto\"><h1>Not allowed</h1><p>{text}.</p>\
         <p>Open the address that <code>flexteam studio</code> or <code>flexteam run --monitor</code> printed when it started: it carries the token.</p></body></html>"
    );
    (
        axum::http::StatusCode::UNAUTHORIZED,
        [(header::CONTENT_TYPE, "text/html; charset=utf-8")],
        html,
    )
        .into_response()
}

/// `Ok(Some(cookie))` when the request authenticated with `?token=` and should get the cookie.
fn authorize(token: Option<&str>, request: &Request) -> Result<Option<HeaderValue>, ApiError> {
    let headers = request.headers();
    let Some(token) = token else {
        return loopback_only(headers).map(|()| None);
    };
    let bearer = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        // The scheme's name is case-insensitive (RFC 9110, 11.1).
        .and_then(|v| v.split_once(' '))
        .filter(|(scheme, _)| scheme.eq_ignore_ascii_case("bearer"))
        .map(|(_, b)| b.trim());
    if bearer.is_some_and(|b| same(b, token)) {
        return Ok(None);
    }
    let cookie_ok = headers
        .get_all(header::COOKIE)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(';'))
        .filter_map(|c| c.trim().strip_prefix(COOKIE)?.strip_prefix('='))
        .any(|c| same(c, token));
    if cookie_ok {
        return Ok(None);
    }
    let query = Query::<HashMap<String, String>>::try_from_uri(request.uri())
        .map(|q| q.0)
        .unwrap_or_default();
    if query.get("token").is_some_and(|q| same(q, token)) {
        return Ok(cookie_for(token));
    }
    let message = if bearer.is_some() || query.contains_key("token") {
        "the token does not match this studio's token"
    } else {
        "this studio was started with --token: send `Authorization: Bearer <token>`, or open the URL it printed (it carries ?token=)"
    };
    Err(ApiError::unauthorized(message))
}

/// The cookie, when the token can be written into one as it is (printable ASCII without
/// separators); other tokens keep working through the header and the query.
fn cookie_for(token: &str) -> Option<HeaderValue> {
    let safe = token
        .bytes()
        .all(|b| b.is_ascii_alphanumeric() || b"-._~+/=!#$%&'*^`|".contains(&b));
    if !safe {
        return None;
    }
    HeaderValue::from_str(&format!(
        "{COOKIE}={token}; Path=/; HttpOnly; SameSite=Strict"
    ))
    .ok()
}

/// Compares without stopping at the first difference, so response times do not reveal
/// how much of a guessed token was right.
fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    let mut diff = a.len() ^ b.len();
    for i in 0..a.len().max(b.len()) {
        let x = a.get(i).copied().unwrap_or(0);
        let y = b.get(i).copied().unwrap_or(0);
        diff |= usize::from(x ^ y);
    }
    diff == 0
}

/// Without a token the server is bound to loopback (the CLI refuses anything else), but a
/// page of another site could still reach it by a rebound DNS name; its `Host` (and
/// `Origin`) then names that site, and the request is refused. Clients that send neither
/// (tests, scripts) are on this machine anyway.
fn loopback_only(headers: &HeaderMap) -> Result<(), ApiError> {
    let host = headers.get(header::HOST).and_then(|v| v.to_str().ok());
    if let Some(h) = host
        && !is_loopback(h)
    {
        return Err(ApiError::unauthorized(format!(
            "requests must be addressed to 127.0.0.1 or localhost, not `{h}`; to serve other machines, start the studio with --token"
        )));
    }
    let origin = headers.get(header::ORIGIN).and_then(|v| v.to_str().ok());
    if let Some(o) = origin {
        let authority = o.split_once("://").map_or(o, |(_, rest)| rest);
        // An opaque origin (`null`: a sandboxed frame, a data: page) may come from any site.
        if o == "null" || !is_loopback(authority) {
            return Err(ApiError::unauthorized(format!(
                "a page from `{o}` may not use this studio; open it at the URL `flexteam studio` printed"
            )));
        }
    }
    Ok(())
}

/// Whether a `host[:port]` names this machine: `localhost`, `127.0.0.0/8` or `[::1]`.
pub fn is_loopback(authority: &str) -> bool {
    let host = if let Some(rest) = authority.strip_prefix('[') {
        rest.split(']').next().unwrap_or_default()
    } else if authority.matches(':').count() > 1 {
        authority
    } else {
        authority.split(':').next().unwrap_or_default()
    };
    let host = host.trim_end_matches('.');
    if host.eq_ignore_ascii_case("localhost") {
        return true;
    }
    host.parse::<std::net::IpAddr>()
        .is_ok_and(|ip| ip.is_loopback())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_names_are_recognised_and_others_are_not() {
        for h in [
            "localhost",
            "localhost:7878",
            "127.0.0.1",
            "127.1.2.3:80",
            "[::1]:7878",
            "::1",
            "LOCALHOST.",
        ] {
            assert!(is_loopback(h), "{h}");
        }
        for h in [
            "example.com",
            "192.168.1.2:7878",
            "[::2]:1",
            "10.0.0.1",
            "localhost.evil.com",
            "",
        ] {
            assert!(!is_loopback(h), "{h}");
        }
    }

    #[test]
    fn tokens_compare_only_when_equal() {
        assert!(same("abc", "abc"));
        assert!(!same("abc", "abd"));
        assert!(!same("abc", "abcd"));
        assert!(!same("", "a"));
    }
}
