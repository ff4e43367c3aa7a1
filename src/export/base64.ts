/** Base64 of bytes or a Blob through the browser's own encoder (FileReader), fast even for large PNGs. */
export async function blobToBase64(blob: Blob): Promise<string> {
  const url = await new Promise<string>((resolve, reject) => {
    const reader = new FileReader();
    reader.onload = () => resolve(reader.result as string);
    reader.onerror = () => reject(reader.error ?? new Error('could not read the image'));
    reader.readAsDataURL(blob);
  });
  return url.slice(url.indexOf(',') + 1);
}

export function bytesToBase64(bytes: Uint8Array): Promise<string> {
  return blobToBase64(new Blob([bytes as Uint8Array<ArrayBuffer>]));
}
