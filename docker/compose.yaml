# SPDX-License-Identifier: Apache-2.0
# The server plus one scripted client session that clears the default pile.
#   docker compose -f docker/compose.yaml up --build
services:
  server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: adom:latest
    ports:
      - "50051:50051"
    stop_signal: SIGTERM
    stop_grace_period: 15s
  client:
    image: adom:latest
    depends_on:
      server:
        condition: service_healthy
    entrypoint: ["adom-client", "--server", "server:50051", "clear", "--seed", "1", "--selector", "kba"]
