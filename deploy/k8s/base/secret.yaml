# TEMPLATE — DO NOT DEPLOY THESE VALUES. Replace both placeholders before applying, e.g.
#   kubectl -n photonfarm create secret generic photonfarm-tokens \
#     --from-literal=PHOTONFARM_CLIENT_TOKEN="$(openssl rand -hex 32)" \
#     --from-literal=PHOTONFARM_WORKER_TOKEN="$(openssl rand -hex 32)" \
#     --dry-run=client -o yaml > my-secret.yaml
# or swap this file for a secretGenerator / SealedSecret / ExternalSecret in your overlay.
# Each value may hold several comma-separated tokens (rotation: add the new, roll, drop the old).
apiVersion: v1
kind: Secret
metadata:
  name: photonfarm-tokens
type: Opaque
stringData:
  PHOTONFARM_CLIENT_TOKEN: "CHANGE-ME-client-token"
  PHOTONFARM_WORKER_TOKEN: "CHANGE-ME-worker-token"
