# Base + KEDA autoscaling of the workers on the server's queue (needs KEDA installed:
# its CRDs ScaledObject/TriggerAuthentication, and a Prometheus that scrapes the server).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
  - scaledobject.yaml
