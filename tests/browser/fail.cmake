# A test that cannot run fails with MESSAGE (cmake -DMESSAGE=... -P fail.cmake).
message(FATAL_ERROR "${MESSAGE}")
