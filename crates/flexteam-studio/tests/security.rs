//! The security model through `oneshot`: the token (required, accepted, refused), loopback-only hosts without one, the request size limit, and the monitor-only server.

mod common;

use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use common::{Fixture, assert_error, example, send, send_raw};
use serde_json::json;

fn get(uri: &str) -> axum::http::request::Builder {
    Request::builder().method("GET").uri(uri)
}

#[tokio::test]
async fn with_a_token_every_request_needs_it() {
    let f = Fixture::with_token(Some("s3cret-token"));
    for uri in [
        "/api/workspace",
        "/api/files/palletizing.xml",
        "/api/versions/palletizing.xml",
        "/api/openapi.json",
        "/",
        "/assets/x.js",
    ] {
        let got = send(&f.app, get(uri).body(Body::empty()).expect("request")).await;
        assert_error(&got, StatusCode::UNAUTHORIZED, "unauthorized");
    }
    let post = f.post("/api/analyze", json!({"text": "<x/>"})).await;
    assert_error(&post, StatusCode::UNAUTHORIZED, "unauthorized");
    let wrong = send(
        &f.app,
        get("/api/workspace")
            .header(header::AUTHORIZATION, "Bearer s3cret-tokem")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_error(&wrong, StatusCode::UNAUTHORIZED, "unauthorized");
    let wrong_query = send(
        &f.app,
        get("/api/workspace?token=nope")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_error(&wrong_query, StatusCode::UNAUTHORIZED, "unauthorized");
}

/// Regression: a browser opening the studio with a wrong token was shown the JSON error raw.
#[tokio::test]
async fn a_browser_refused_for_its_token_gets_a_page_saying_why() {
    let f = Fixture::with_token(Some("s3cret-token"));
    let got = send_raw(
        &f.app,
        get("/?token=nope")
            .header(header::ACCEPT, "text/html,application/xhtml+xml,*/*;q=0.8")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_eq!(got.0, StatusCode::UNAUTHORIZED);
    let page = String::from_utf8_lossy(&got.1);
    assert!(
        page.starts_with("<!doctype html>")
            && page.contains("the token does not match this studio's token")
            && page.contains("it carries the token"),
        "{page}"
    );
    // The web app's API calls keep the JSON error.
    let api = send(
        &f.app,
        get("/api/workspace?token=nope")
            .header(header::ACCEPT, "text/html")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_error(&api, StatusCode::UNAUTHORIZED, "unauthorized");
}

#[tokio::test]
async fn the_token_is_accepted_as_bearer_query_or_the_cookie_the_query_sets() {
    let f = Fixture::with_token(Some("s3cret-token"));
    // The scheme's name in any case, as HTTP has it (a lowercase `bearer` was refused).
    for scheme in ["Bearer", "bearer", "BEARER"] {
        let bearer = send(
            &f.app,
            get("/api/workspace")
                .header(header::AUTHORIZATION, format!("{scheme} s3cret-token"))
                .body(Body::empty())
                .expect("request"),
        )
        .await;
        assert_eq!(bearer.0, StatusCode::OK, "{scheme}: {}", bearer.1);
    }

    let response = tower::ServiceExt::oneshot(
        f.app.clone(),
        get("/?token=s3cret-token")
            .body(Body::empty())
            .expect("request"),
    )
    .await
    .expect("an answer");
    assert_eq!(response.status(), StatusCode::OK);
    let cookie = response
        .headers()
        .get(header::SET_COOKIE)
        .and_then(|v| v.to_str().ok())
        .expect("a cookie")
        .to_string();
    assert!(
        cookie.contains("HttpOnly") && cookie.contains("SameSite=Strict"),
        "{cookie}"
    );
    let pair = cookie.split(';').next().expect("name=value");

    let with_cookie = send(
        &f.app,
        get("/api/workspace")
            .header(header::COOKIE, format!("other=1; {pair}"))
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_eq!(with_cookie.0, StatusCode::OK, "{}", with_cookie.1);
    let bad_cookie = send(
        &f.app,
        get("/api/workspace")
            .header(header::COOKIE, "flexteam_token=guess")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_error(&bad_cookie, StatusCode::UNAUTHORIZED, "unauthorized");
}

#[tokio::test]
async fn without_a_token_only_loopback_hosts_and_origins_are_answered() {
    let f = Fixture::new();
    for host in ["127.0.0.1:7878", "localhost:7878", "[::1]:7878"] {
        let ok = send(
            &f.app,
            get("/api/workspace")
                .header(header::HOST, host)
                .body(Body::empty())
                .expect("request"),
        )
        .await;
        assert_eq!(ok.0, StatusCode::OK, "{host}");
    }
    // A DNS-rebinding page: its own name, resolved to 127.0.0.1.
    let rebound = send(
        &f.app,
        get("/api/workspace")
            .header(header::HOST, "evil.example:7878")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_error(&rebound, StatusCode::UNAUTHORIZED, "unauthorized");
    let cross_site = send(
        &f.app,
        Request::builder()
            .method("POST")
            .uri("/api/files")
            .header(header::HOST, "127.0.0.1:7878")
            .header(header::ORIGIN, "https://evil.example")
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from(json!({"path": "x.xml"}).to_string()))
            .expect("request"),
    )
    .await;
    assert_error(&cross_site, StatusCode::UNAUTHORIZED, "unauthorized");
    assert!(!f.root().join("x.xml").exists());
    // Regression: `Origin: null` was let through. Sandboxed frames and data: pages of any
    // site send it, and a WebSocket is not held back by CORS, so any page could watch a
    // live run.
    let opaque = send(
        &f.app,
        get("/api/live")
            .header(header::HOST, "127.0.0.1:7878")
            .header(header::ORIGIN, "null")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_error(&opaque, StatusCode::UNAUTHORIZED, "unauthorized");
    let same_site = send(
        &f.app,
        get("/api/workspace")
            .header(header::HOST, "127.0.0.1:7878")
            .header(header::ORIGIN, "http://127.0.0.1:7878")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_eq!(same_site.0, StatusCode::OK);
}

#[tokio::test]
async fn bodies_over_eight_mebibytes_are_refused_as_too_large() {
    let f = Fixture::new();
    let big = "x".repeat(flexteam_studio::MAX_BODY_BYTES);
    let got = f.post("/api/analyze", json!({"text": big})).await;
    assert_error(&got, StatusCode::PAYLOAD_TOO_LARGE, "too_large");
    let fits = f
        .post("/api/analyze", json!({"text": "x".repeat(1024 * 1024)}))
        .await;
    assert_eq!(fits.0, StatusCode::OK);
    // Also a streamed body without a length.
    let chunks = futures_util::stream::iter(
        (0..9).map(|_| Ok::<_, std::io::Error>(axum::body::Bytes::from(vec![b' '; 1024 * 1024]))),
    );
    let streamed = send(
        &f.app,
        Request::builder()
            .method("POST")
            .uri("/api/analyze")
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from_stream(chunks))
            .expect("request"),
    )
    .await;
    assert_error(&streamed, StatusCode::PAYLOAD_TOO_LARGE, "too_large");
}

#[tokio::test]
async fn malformed_json_is_a_bad_request_in_the_error_shape() {
    let f = Fixture::new();
    let got = send(
        &f.app,
        Request::builder()
            .method("POST")
            .uri("/api/analyze")
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from("{not json"))
            .expect("request"),
    )
    .await;
    assert_error(&got, StatusCode::BAD_REQUEST, "bad_request");
    let no_type = send(
        &f.app,
        Request::builder()
            .method("POST")
            .uri("/api/analyze")
            .body(Body::from("{}"))
            .expect("request"),
    )
    .await;
    assert_error(&no_type, StatusCode::BAD_REQUEST, "bad_request");
}

#[tokio::test]
async fn the_openapi_description_lists_every_endpoint() {
    let f = Fixture::new();
    let (status, doc) = f.get("/api/openapi.json").await;
    assert_eq!(status, StatusCode::OK);
    assert!(doc["openapi"].as_str().is_some_and(|v| v.starts_with("3.")));
    let paths = doc["paths"].as_object().expect("paths");
    for (path, method) in [
        ("/api/workspace", "get"),
        ("/api/files", "post"),
        ("/api/files/{path}", "get"),
        ("/api/files/{path}", "put"),
        ("/api/analyze", "post"),
        ("/api/edit", "post"),
        ("/api/derive", "post"),
        ("/api/derive/drops", "post"),
        ("/api/simulate", "post"),
        ("/api/live", "post"),
        ("/api/live", "get"),
        ("/api/live/{id}/ws", "get"),
    ] {
        assert!(
            paths.get(path).and_then(|p| p.get(method)).is_some(),
            "{method} {path}"
        );
    }
    let schemas = doc["components"]["schemas"].as_object().expect("schemas");
    for name in [
        "Document",
        "Edit",
        "SimResult",
        "LiveMessage",
        "ErrorBody",
        "GoalStack",
        "RunReport",
    ] {
        assert!(
            schemas.contains_key(name),
            "{name}: {:?}",
            schemas.keys().collect::<Vec<_>>()
        );
    }
}

#[tokio::test]
async fn other_paths_serve_the_web_app_and_unknown_api_paths_are_json_404s() {
    let f = Fixture::new();
    for uri in ["/", "/editor/palletizing.xml", "/live"] {
        let (status, body) = send_raw(&f.app, get(uri).body(Body::empty()).expect("request")).await;
        assert_eq!(status, StatusCode::OK, "{uri}");
        let html = String::from_utf8_lossy(&body);
        assert!(
            html.contains("<html")
                || html.contains("<!doctype html")
                || html.contains("<!DOCTYPE html"),
            "{uri}: {html}"
        );
    }
    let (status, _) = send_raw(
        &f.app,
        get("/assets/missing-1234.js")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    for uri in ["/api/nope", "/api", "/api/files"] {
        let got = f.get(uri).await;
        if uri == "/api/files" {
            assert_eq!(got.0, StatusCode::METHOD_NOT_ALLOWED, "{uri}");
            assert_eq!(got.1["error"]["code"], "bad_request", "{}", got.1);
        } else {
            assert_error(&got, StatusCode::NOT_FOUND, "not_found");
        }
    }
}

#[tokio::test]
async fn a_monitor_only_server_has_no_files() {
    let app = flexteam_studio::app(flexteam_studio::AppState::new(None, None));
    let (status, ws) = send(
        &app,
        get("/api/workspace").body(Body::empty()).expect("request"),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(
        (ws["has_files"].clone(), ws["files"].clone()),
        (json!(false), json!([]))
    );
    let got = send(
        &app,
        get("/api/files/palletizing.xml")
            .body(Body::empty())
            .expect("request"),
    )
    .await;
    assert_error(&got, StatusCode::NOT_FOUND, "not_found");
    // Analysis and simulation need no workspace.
    let sim = send(
        &app,
        common::request(
            "POST",
            "/api/simulate",
            Some(json!({"text": example("stamping.xml")})),
        ),
    )
    .await;
    assert_eq!(sim.0, StatusCode::OK, "{}", sim.1);
}

#[test]
fn every_error_code_has_its_status_and_the_one_body_shape() {
    use flexteam_studio::ApiError;
    use flexteam_studio::api::ErrorCode;
    let cases = [
        (ErrorCode::NotFound, 404, "not_found"),
        (ErrorCode::BadRequest, 400, "bad_request"),
        (ErrorCode::OutsideWorkspace, 403, "outside_workspace"),
        (ErrorCode::Conflict, 409, "conflict"),
        (ErrorCode::InvalidModel, 422, "invalid_model"),
        (ErrorCode::TooLarge, 413, "too_large"),
        (ErrorCode::Unauthorized, 401, "unauthorized"),
        (ErrorCode::Internal, 500, "internal"),
    ];
    for (code, status, name) in cases {
        let e = ApiError::new(code, "why");
        assert_eq!(e.status().as_u16(), status, "{name}");
        let body = serde_json::to_value(flexteam_studio::api::ErrorBody {
            error: flexteam_studio::api::ErrorDetail {
                code,
                message: "why".into(),
            },
        })
        .expect("json");
        assert_eq!(body, json!({"error": {"code": name, "message": "why"}}));
    }
}
