# The wearables allowed to post to the command post: one bearer token per device, and the agent it reports for.
# These tokens are the demo's: a deployment must put its own (e.g. `openssl rand -hex 24`) in a file only the
# command post can read, and pass it as devices_file.
devices:
  - {device: vest-responder1, token: demo-token-responder1-6f1c9a, agent: responder1}
  - {device: vest-responder2, token: demo-token-responder2-b27e04, agent: responder2}
# Who may confirm or discard victims from the status page (Authorization: Bearer <token>); the demo's.
commanders:
  - {name: incident-commander, token: demo-commander-token-3d91f7}
