"""balloon.import_mesh(): numpy arrays through the import policy, on meshes this test builds itself."""
import math

import numpy as np
import pytest

import balloon


def icosphere(level, radius):
    """The icosahedron split 1 -> 4 at edge midpoints `level` times, projected on the sphere
    (written here, independently of the library's icosphere)."""
    t = (1 + 5 ** 0.5) / 2
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
             (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
             (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [np.array(v, float) / np.linalg.norm(v) for v in verts]
    for _ in range(level):
        midpoint = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                midpoint[key] = len(verts) - 1
            return midpoint[key]
        split = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            split += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = split
    return np.array(verts) * radius, np.array(faces)


def signed_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return np.einsum("ij,ij->i", np.cross(a, b), c).sum() / 6.0


def write_obj(path, V, F):
    with open(path, "w") as f:
        f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in V)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in F)
    return str(path)


def test_icosphere_obj_counts_and_volume(tmp_path):
    r = 0.5
    V0, F0 = icosphere(3, r)
    assert np.dot(np.cross(V0[F0[0, 1]] - V0[F0[0, 0]], V0[F0[0, 2]] - V0[F0[0, 0]]), V0[F0[0, 0]]) > 0  # outward
    V, F = balloon.import_mesh(write_obj(tmp_path / "ico3.obj", V0, F0))
    assert V.shape == (642, 3) and V.dtype == np.float64
    assert F.shape == (1280, 3) and F.dtype == np.int32
    assert F.min() == 0 and F.max() == 641
    sphere = 4 / 3 * math.pi * r**3
    volume = signed_volume(V, F)
    # SPEC: the level-3 icosphere's volume is 8.6e-3 below the sphere's (inscribed: always below).
    assert volume / sphere - 1 == pytest.approx(-8.6e-3, abs=0.05e-3)
    assert volume == pytest.approx(signed_volume(V0, F0), rel=1e-14)  # the file's own mesh, as written
    # every vertex on the sphere
    assert np.allclose(np.linalg.norm(V, axis=1), r, rtol=1e-14)


def test_triangle_soup_is_welded_and_inward_faces_flipped(tmp_path):
    V0, F0 = icosphere(2, 1.0)
    soup_V = V0[F0[:, ::-1].reshape(-1)]  # every triangle its own three corners, wound inward
    soup_F = np.arange(len(soup_V)).reshape(-1, 3)
    path = write_obj(tmp_path / "soup.obj", soup_V, soup_F)
    V, F = balloon.import_mesh(path)
    assert V.shape == (162, 3) and F.shape == (320, 3)  # welded back to level 2 (SPEC: 162 vertices)
    assert signed_volume(V, F) == pytest.approx(signed_volume(V0, F0), rel=1e-13)  # and flipped outward
    Vn, Fn = balloon.import_mesh(path, weld=False)
    assert Vn.shape == (960, 3) and Fn.shape == (320, 3)  # as stored: nothing welded


def test_the_project_meshes_match_their_readme(source_dir):
    # meshes/README.md: bear.obj has 2562 vertices, 5120 faces, volume 0.0658656 m^3.
    V, F = balloon.import_mesh(f"{source_dir}/meshes/bear.obj", require_valid=True)
    assert V.shape == (2562, 3) and F.shape == (5120, 3)
    assert signed_volume(V, F) == pytest.approx(0.0658656, rel=1e-6)


def test_open_mesh_is_returned_unless_required_valid(tmp_path):
    path = tmp_path / "open.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    V, F = balloon.import_mesh(str(path))
    assert V.tolist() == [[0, 0, 0], [1, 0, 0], [0, 1, 0]] and F.tolist() == [[0, 1, 2]]
    with pytest.raises(balloon.InvalidInput, match="boundary edges"):
        balloon.import_mesh(str(path), require_valid=True)


def test_import_errors(tmp_path):
    with pytest.raises(balloon.IoError, match="no such file") as e:
        balloon.import_mesh(str(tmp_path / "missing.obj"))
    assert isinstance(e.value, OSError) and isinstance(e.value, balloon.Error)
    (tmp_path / "empty.ply").write_text("")
    with pytest.raises(balloon.IoError, match="empty"):
        balloon.import_mesh(str(tmp_path / "empty.ply"))
    V0, F0 = icosphere(1, 1.0)
    path = write_obj(tmp_path / "ico1.obj", V0, F0)
    with pytest.raises(balloon.IoError, match="exceed the limit of 10"):  # 80 faces
        balloon.import_mesh(path, max_faces=10)
