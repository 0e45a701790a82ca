#include "client/web/web_api.h"

#include <cstdlib>
#include <vector>

#include <google/protobuf/util/json_util.h>
#include <nlohmann/json.hpp>

#include "api/translate.h"
#include "client/boundary_proto.h"
#include "client/merged_view_image.h"
#include "client/web/map_tiles.h"
#include "core/io/map_image.h"

namespace fleetslam::web {
namespace {

HttpReply JsonReply(const nlohmann::json& j) { return {200, "application/json", j.dump(), {}}; }

// proto3 JSON mapping, as `fleetslam ... --json` prints it: the proto's field names, every field.
HttpReply ProtoReply(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  HttpReply reply;
  if (!google::protobuf::util::MessageToJsonString(message, &reply.body, options).ok()) {
    return ErrorReply(Status(StatusCode::kInternal, "cannot print the answer as JSON"));
  }
  return reply;
}

HttpReply PngReply(const std::string& bytes) { return {200, "image/png", bytes, {}}; }

StatusOr<std::string> Required(const HttpParams& params, const std::string& name) {
  const auto it = params.find(name);
  if (it == params.end() || it->second.empty()) return InvalidArgument("query parameter \"" + name + "\" is required");
  return it->second;
}

std::string MapParam(const HttpParams& params) {
  const auto it = params.find("map");
  return it == params.end() || it->second.empty() ? std::string("default") : it->second;
}

StatusOr<double> NumberParam(const HttpParams& params, const std::string& name, double fallback) {
  const auto it = params.find(name);
  if (it == params.end() || it->second.empty()) return fallback;
  char* end = nullptr;
  const double value = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0') {
    return InvalidArgument("query parameter \"" + name + "\": \"" + it->second + "\" is not a number");
  }
  return value;
}

StatusOr<int64_t> IntegerParam(const HttpParams& params, const std::string& name) {
  FLEETSLAM_ASSIGN_OR_RETURN(const std::string text, Required(params, name));
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0') {
    return InvalidArgument("query parameter \"" + name + "\": \"" + text + "\" is not an integer");
  }
  return static_cast<int64_t>(value);
}

}  // namespace

int HttpStatusOf(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return 200;
    case StatusCode::kInvalidArgument:
    case StatusCode::kOutOfRange: return 400;
    case StatusCode::kUnauthenticated: return 401;
    case StatusCode::kPermissionDenied: return 403;
    case StatusCode::kNotFound: return 404;
    case StatusCode::kFailedPrecondition:
    case StatusCode::kAlreadyExists: return 409;
    case StatusCode::kResourceExhausted: return 429;
    case StatusCode::kUnavailable: return 503;
    case StatusCode::kDeadlineExceeded: return 504;
    default: return 502;
  }
}

HttpReply ErrorReply(const Status& status) {
  return {HttpStatusOf(status.code()), "application/json", nlohmann::json{{"error", status.ToString()}}.dump(), {}};
}

HttpReply WebApi::Handle(const std::string& path, const HttpParams& params, bool* found) {
  *found = true;
  if (path == "/api/status") return Status();
  if (path == "/api/trajectory") return Trajectory(params);
  if (path == "/api/objects") return Objects(params);
  if (path == "/api/boundaries.geojson") return Boundaries(params);
  if (path == "/api/tiles") return Tiles(params);
  if (path == "/api/tile.png") return Tile(params);
  if (path == "/api/map.png") return MapPng(params);
  if (path == "/api/merged-view") return MergedView(params, false);
  if (path == "/api/merged-view.png") return MergedView(params, true);
  *found = false;
  return ErrorReply(NotFound(path + " is not an endpoint of the web map"));
}

HttpReply WebApi::Status() {
  const auto s = client_->GetStatus();
  return s.ok() ? ProtoReply(*s) : ErrorReply(s.status());
}

HttpReply WebApi::Trajectory(const HttpParams& params) {
  const auto vehicle = Required(params, "vehicle");
  if (!vehicle.ok()) return ErrorReply(vehicle.status());
  const auto t = client_->GetTrajectory(*vehicle);
  if (!t.ok()) return ErrorReply(t.status());
  nlohmann::json points = nlohmann::json::array();
  for (const auto& n : t->nodes()) {
    points.push_back({n.t_world_vehicle().x_m(), n.t_world_vehicle().y_m(), n.t_world_vehicle().yaw_rad()});
  }
  return JsonReply({{"vehicle_id", *vehicle}, {"source", v1::PoseSource_Name(t->source())}, {"points", points}});
}

HttpReply WebApi::Objects(const HttpParams& params) {
  const auto vehicle = Required(params, "vehicle");
  if (!vehicle.ok()) return ErrorReply(vehicle.status());
  const auto r = client_->GetDynamicObjects(*vehicle);
  return r.ok() ? ProtoReply(*r) : ErrorReply(r.status());
}

StatusOr<v1::MapStatus> WebApi::MapStatusOf(const std::string& map_id) {
  FLEETSLAM_ASSIGN_OR_RETURN(const v1::GetStatusResponse status, client_->GetStatus());
  for (const auto& m : status.maps()) {
    if (m.map_id() == map_id) return m;
  }
  return NotFound("map \"" + map_id + "\" is not in the server's status");
}

HttpReply WebApi::Boundaries(const HttpParams& params) {
  const std::string map_id = MapParam(params);
  const auto map = MapStatusOf(map_id);
  if (!map.ok()) return ErrorReply(map.status());
  v1::GetRoadBoundariesRequest request;
  request.set_map_id(map_id);
  const auto r = client_->GetRoadBoundaries(request);
  if (!r.ok()) return ErrorReply(r.status());
  std::vector<BoundaryLine> lines;
  for (const auto& b : r->boundaries()) lines.push_back(ToBoundaryLine(b));
  const auto geojson = BoundariesGeoJson(lines, FromProto(map->geodetic_origin()));
  if (!geojson.ok()) return ErrorReply(geojson.status());
  HttpReply reply = JsonReply(*geojson);
  reply.content_type = "application/geo+json";
  return reply;
}

HttpReply WebApi::Tiles(const HttpParams& params) {
  const std::string map_id = MapParam(params);
  const auto map = MapStatusOf(map_id);
  if (!map.ok()) return ErrorReply(map.status());
  const double resolution_m = map->resolution_m();
  nlohmann::json tiles = nlohmann::json::array();
  if (map->has_extent()) {
    v1::GetMapRequest request;
    request.set_map_id(map_id);
    request.set_resolution_m(resolution_m * kListingFactor);
    request.set_format(v1::MAP_FORMAT_CELLS);
    const auto coarse = client_->GetMap(request);
    // An empty map (nothing inserted yet) is FAILED_PRECONDITION: no tiles.
    if (!coarse.ok() && coarse.status().code() != StatusCode::kFailedPrecondition) return ErrorReply(coarse.status());
    if (coarse.ok()) {
      for (const TileIndex& t : TilesWithData(FromProto(coarse->grid()), resolution_m)) tiles.push_back({t.i, t.j});
    }
  }
  return JsonReply({{"map_id", map_id},
                    {"resolution_m", resolution_m},
                    {"tile_edge_m", TileEdgeM(resolution_m)},
                    {"tile_cells", kTileCells},
                    {"tiles", tiles}});
}

HttpReply WebApi::Tile(const HttpParams& params) {
  const std::string map_id = MapParam(params);
  const auto i = IntegerParam(params, "i");
  if (!i.ok()) return ErrorReply(i.status());
  const auto j = IntegerParam(params, "j");
  if (!j.ok()) return ErrorReply(j.status());
  const auto map = MapStatusOf(map_id);
  if (!map.ok()) return ErrorReply(map.status());
  v1::GetMapRequest request;
  request.set_map_id(map_id);
  *request.mutable_region() = ToProto(TileRegion({*i, *j}, map->resolution_m()));
  request.set_format(v1::MAP_FORMAT_PNG);
  const auto r = client_->GetMap(request);
  return r.ok() ? PngReply(r->image()) : ErrorReply(r.status());
}

HttpReply WebApi::MapPng(const HttpParams& params) {
  v1::GetMapRequest request;
  request.set_map_id(MapParam(params));
  request.set_format(v1::MAP_FORMAT_PNG);
  const auto r = client_->GetMap(request);
  if (!r.ok()) return ErrorReply(r.status());
  HttpReply reply = PngReply(r->image());
  reply.headers = {{"X-Origin-X-M", std::to_string(r->grid().origin_x_m())},
                   {"X-Origin-Y-M", std::to_string(r->grid().origin_y_m())},
                   {"X-Resolution-M", std::to_string(r->grid().resolution_m())}};
  return reply;
}

HttpReply WebApi::MergedView(const HttpParams& params, bool png) {
  const auto ego = Required(params, "ego");
  if (!ego.ok()) return ErrorReply(ego.status());
  const auto radius_m = NumberParam(params, "radius", 50.0);
  if (!radius_m.ok()) return ErrorReply(radius_m.status());
  auto r = client_->GetMergedView(*ego, *radius_m);
  if (!r.ok()) return ErrorReply(r.status());
  if (png) {
    const auto image = EncodeRgbPng(DrawMergedView(*r, 400));
    if (!image.ok()) return ErrorReply(image.status());
    return PngReply(std::string(image->begin(), image->end()));
  }
  r->mutable_grid()->clear_cells();  // the picture has them; the page needs the objects and warnings
  return ProtoReply(*r);
}

}  // namespace fleetslam::web
