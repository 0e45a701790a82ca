# Credentials and roles without transport (docs/security.md): principals, the tokens file (SHA-256 hashes,
# OpenSSL libcrypto) and the authorization decision. The server authenticates callers and asks here.
fleetslam_library(fleetslam_security
  SOURCES principal.cc token_store.cc authorization.cc principal_limits.cc
  DEPS fleetslam_common)
target_link_libraries(fleetslam_security PRIVATE OpenSSL::Crypto yaml-cpp)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_security_test SOURCES token_store_test.cc authorization_test.cc principal_limits_test.cc
                 DEPS fleetslam_security OpenSSL::Crypto)
endif()
