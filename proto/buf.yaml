# SPDX-License-Identifier: Apache-2.0
version: v2
lint:
  use:
    - STANDARD
breaking:
  use:
    - FILE
