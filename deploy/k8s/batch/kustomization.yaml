# The Indexed Job mode (no server): `kustomize build deploy/k8s/batch | kubectl apply -f -`,
# after editing indexed-job.yaml (scene, FRAME_MODE camera|animation, completions = cameras or frames).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: photonfarm
resources:
  - indexed-job.yaml
images:
  - name: photonfarm-worker
    newName: registry.example.com/photonfarm/worker # CHANGE-ME
    newTag: latest
