//! The web app, embedded in the binary at compile time (`web/dist`, or the placeholder page `build.rs` writes when it could not be built), served with an SPA fallback to `index.html`.

use axum::http::{HeaderValue, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};
use rust_embed::Embed;

#[derive(Embed)]
#[folder = "$FLEXTEAM_WEB_DIST"]
struct Web;

/// Whether the real web app was embedded (false: the placeholder page).
pub fn web_app_built() -> bool {
    env!("FLEXTEAM_WEB_BUILT") == "1"
}

/// `GET` of any non-API path.
pub async fn serve(uri: Uri) -> Response {
    let path = uri.path().trim_start_matches('/');
    if let Some(r) = file(path) {
        return r;
    }
    // A missing script, style or image is a 404: answering the app's HTML for it would
    // fail in the browser with a confusing syntax error. Anything else is a route of the
    // app (`/editor/palletizing.xml`), which the app's own router shows.
    const STATIC: &[&str] = &[
        ".js",
        ".mjs",
        ".css",
        ".map",
        ".png",
        ".jpg",
        ".svg",
        ".ico",
        ".woff",
        ".woff2",
        ".wasm",
        ".webmanifest",
    ];
    if path.starts_with("assets/") || STATIC.iter().any(|ext| path.ends_with(ext)) {
        return (
            StatusCode::NOT_FOUND,
            "no such file in the studio's web app",
        )
            .into_response();
    }
    file("index.html").unwrap_or_else(|| {
        (
            StatusCode::NOT_FOUND,
            "the studio's web app has no index.html",
        )
            .into_response()
    })
}

fn file(path: &str) -> Option<Response> {
    let path = if path.is_empty() { "index.html" } else { path };
    let f = Web::get(path)?;
    let mime = f.metadata.mimetype();
    // Vite puts content hashes into the names under assets/: they never change. The page
    // itself must be revalidated so that a new binary's app is picked up.
    let cache = if path.starts_with("assets/") {
        "public, max-age=31536000, immutable"
    } else {
        "no-cache"
    };
    let mut r = f.data.into_owned().into_response();
    let headers = r.headers_mut();
    if let Ok(v) = HeaderValue::from_str(mime) {
        headers.insert(header::CONTENT_TYPE, v);
    }
    headers.insert(header::CACHE_CONTROL, HeaderValue::from_static(cache));
    headers.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    Some(r)
}
