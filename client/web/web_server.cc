#include "client/web/web_server.h"

#include <httplib.h>

#include <chrono>

#include "client/web/web_assets.h"

namespace fleetslam::web {
namespace {

// The page loads only its own files; map tiles are drawn from fetched blobs.
constexpr const char* kContentSecurityPolicy =
    "default-src 'self'; img-src 'self' blob: data:; style-src 'self'; script-src 'self'; connect-src 'self'";

void Send(const HttpReply& reply, httplib::Response* res) {
  res->status = reply.status;
  for (const auto& [name, value] : reply.headers) res->set_header(name, value);
  res->set_header("Cache-Control", "no-store");
  res->set_content(reply.body, reply.content_type);
}

}  // namespace

WebServer::WebServer(WebApi* api, UpdateFanout* fanout, int threads)
    : api_(api), fanout_(fanout), http_(std::make_unique<httplib::Server>()) {
  const auto pool = static_cast<size_t>(threads);
  http_->new_task_queue = [pool] { return new httplib::ThreadPool(pool); };
  http_->set_default_headers(
      {{"X-Content-Type-Options", "nosniff"}, {"Content-Security-Policy", kContentSecurityPolicy}});
  http_->Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    auto subscriber = fanout_->Add();
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, subscriber](size_t, httplib::DataSink& sink) {
          const auto text = fanout_->Next(subscriber.get(), std::chrono::seconds(1));
          if (!text) {  // shutting down
            sink.done();
            return true;
          }
          const std::string out = text->empty() ? std::string(": keep-alive\n\n") : *text;
          return sink.write(out.data(), out.size());
        },
        [this, subscriber](bool) { fanout_->Remove(subscriber); });
  });
  http_->Get(R"(/api/.*)", [this](const httplib::Request& req, httplib::Response& res) {
    bool found = false;
    Send(api_->Handle(req.path, HttpParams(req.params.begin(), req.params.end()), &found), &res);
  });
  http_->Get(R"(/.*)", [](const httplib::Request& req, httplib::Response& res) {
    const WebAsset* asset = FindWebAsset(req.path);
    if (asset == nullptr) {
      Send(ErrorReply(NotFound(req.path + ": no such page (the map is at /)")), &res);
      return;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::string(asset->body), std::string(asset->content_type));
  });
}

WebServer::~WebServer() = default;

Status WebServer::Bind(const ListenAddress& address) {
  const std::string where = address.host + ":" + std::to_string(address.port);
  if (address.port == 0) {
    port_ = http_->bind_to_any_port(address.host);
    if (port_ <= 0) return Status(StatusCode::kUnavailable, "cannot listen on " + where);
  } else {
    if (!http_->bind_to_port(address.host, address.port)) {
      return Status(StatusCode::kUnavailable,
                    "cannot listen on " + where + " (in use, or not an address of this machine)");
    }
    port_ = address.port;
  }
  return Status::Ok();
}

void WebServer::Run() { http_->listen_after_bind(); }

void WebServer::Stop() { http_->stop(); }

}  // namespace fleetslam::web
