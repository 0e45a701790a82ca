// The web map's JSON / PNG / GeoJSON endpoints (docs/clients.md "The live web map"), answered from the gRPC API
// through a FleetClient like any other client: nothing here reaches the server's internals, so `fleetslam web`
// works against a remote server with a viewer's token (scope "*": GetStatus and Subscribe span every map).
// No HTTP library here: client/web/web_server.h routes requests to these and writes the replies.
//   GET /api/status                          GetStatus, proto3 JSON (vehicles with their counters, maps)
//   GET /api/trajectory?vehicle=ID           {vehicle_id, source, points: [[x_m, y_m, yaw_rad], ...]}
//   GET /api/objects?vehicle=ID              GetDynamicObjects, proto3 JSON (world frame)
//   GET /api/boundaries.geojson?map=ID       the map's fused road boundaries, GeoJSON (WGS84; world-frame
//                                            vertices in properties.points_world_m)
//   GET /api/tiles?map=ID                    {map_id, resolution_m, tile_edge_m, tiles: [[i, j], ...]}
//   GET /api/tile.png?map=ID&i=I&j=J         one tile (client/web/map_tiles.h)
//   GET /api/map.png?map=ID                  the whole map, one PNG (X-Origin-X-M, X-Origin-Y-M, X-Resolution-M)
//   GET /api/merged-view?ego=ID&radius=R     GetMergedView, proto3 JSON without the grid's cells
//   GET /api/merged-view.png?ego=ID&radius=R its picture (client/merged_view_image.h)
// Errors: {"error": "CODE: message"} with the HTTP status of the gRPC code (HttpStatusOf).
#pragma once

#include <map>
#include <string>

#include "client/fleet_client.h"
#include "core/common/status.h"

namespace fleetslam::web {

struct HttpReply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::map<std::string, std::string> headers;
};

using HttpParams = std::multimap<std::string, std::string>;  // the query string (httplib::Params)

// 400 INVALID_ARGUMENT / OUT_OF_RANGE, 401 UNAUTHENTICATED, 403 PERMISSION_DENIED, 404 NOT_FOUND, 409
// FAILED_PRECONDITION / ALREADY_EXISTS, 429 RESOURCE_EXHAUSTED, 503 UNAVAILABLE, 504 DEADLINE_EXCEEDED, else 502
// (the gRPC server failed, not the request).
int HttpStatusOf(StatusCode code);
HttpReply ErrorReply(const Status& status);

class WebApi {
 public:
  explicit WebApi(FleetClient* client) : client_(client) {}

  // nullopt-like: `found` false when `path` is not an endpoint of this API.
  HttpReply Handle(const std::string& path, const HttpParams& params, bool* found);

 private:
  HttpReply Status();
  HttpReply Trajectory(const HttpParams& params);
  HttpReply Objects(const HttpParams& params);
  HttpReply Boundaries(const HttpParams& params);
  HttpReply Tiles(const HttpParams& params);
  HttpReply Tile(const HttpParams& params);
  HttpReply MapPng(const HttpParams& params);
  HttpReply MergedView(const HttpParams& params, bool png);
  // The map's native resolution and geodetic origin (GetStatus).
  StatusOr<v1::MapStatus> MapStatusOf(const std::string& map_id);

  FleetClient* client_;
};

}  // namespace fleetslam::web
