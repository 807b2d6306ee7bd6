# photonfarm base: server StatefulSet + Service, worker Deployment, settings and token Secret.
# Validates without any CRD; autoscaling lives in ../overlays/keda or ../overlays/hpa.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: photonfarm
labels:
  - pairs:
      app.kubernetes.io/part-of: photonfarm
    includeSelectors: false
resources:
  - namespace.yaml
  - configmap.yaml
  - secret.yaml
  - server-statefulset.yaml
  - server-service.yaml
  - worker-deployment.yaml
images:
  - name: photonfarm-server
    newName: registry.example.com/photonfarm/server # CHANGE-ME: where you pushed the image
    newTag: latest
  - name: photonfarm-worker
    newName: registry.example.com/photonfarm/worker # CHANGE-ME
    newTag: latest
